// Events list: gateway events from the state messages plus the page's own connection events.
const MAX_EVENTS = 200;

export class EventList {
  constructor(list) {
    this.list = list;
    this.count = 0;
    this.seen = new Set(); // gateway events already listed (a reconnect re-sends the last 50)
  }

  /** ev: {t_s, wall, kind, message}; source 'gateway' or 'page'. */
  add(ev, source = 'gateway') {
    if (source === 'gateway') {
      const key = `${ev.t_s}|${ev.wall}|${ev.kind}|${ev.message}`;
      if (this.seen.has(key)) return;
      this.seen.add(key);
      if (this.seen.size > 2000) this.seen = new Set([...this.seen].slice(-1000));
    }
    const li = document.createElement('li');
    li.dataset.kind = ev.kind || '';
    li.dataset.source = source;
    const t = Number.isFinite(ev.t_s) ? `t=${ev.t_s.toFixed(2)} s` : '';
    const wall = ev.wall || new Date().toISOString().replace(/\.\d+Z$/, 'Z');
    li.innerHTML = '<span class="ev-wall"></span> <span class="ev-t"></span> <span class="ev-kind"></span> <span class="ev-msg"></span>';
    li.querySelector('.ev-wall').textContent = wall;
    li.querySelector('.ev-t').textContent = t;
    li.querySelector('.ev-kind').textContent = ev.kind || '';
    li.querySelector('.ev-msg').textContent = ev.message || '';
    this.list.prepend(li);
    while (this.list.childElementCount > MAX_EVENTS) this.list.lastElementChild.remove();
    this.count++;
  }

  page(kind, message) {
    this.add({ kind, message }, 'page');
  }
}
