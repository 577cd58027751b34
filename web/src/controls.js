// Operator controls, built only when /api/info `control` is true: one input + Apply per entry of
// `controls`; Apply sends {"type":"write","id","name","value"} (value in the register's unit) and
// shows the gateway's ack or its error text. The gateway validates; the page only refuses
// non-numbers.

const MODE_LABELS = { 0: '0 AHC (feed-forward + PID)', 1: '1 paper (PID only)', 2: '2 off' };

export class Controls {
  /** send(msg) -> bool (false when not connected). */
  constructor(container, controls, send) {
    this.send = send;
    this.nextId = 1;
    this.pending = new Map(); // id -> {name, timer}
    this.items = new Map();
    this.acks = [];
    const form = document.createElement('div');
    form.id = 'controls-form';
    for (const c of controls) {
      const row = document.createElement('div');
      row.className = 'control';
      row.dataset.name = c.name;
      const label = document.createElement('label');
      const id = `ctl-${c.name}`;
      label.htmlFor = id;
      label.textContent = `${c.name}${c.unit ? ` (${c.unit})` : ''}`;
      let input;
      if (c.name === 'ahc_mode') {
        input = document.createElement('select');
        const lo = Number.isFinite(c.min) ? c.min : 0, hi = Number.isFinite(c.max) ? c.max : 2;
        for (let v = lo; v <= hi; v++) {
          const o = document.createElement('option');
          o.value = String(v);
          o.textContent = MODE_LABELS[v] || String(v);
          input.appendChild(o);
        }
      } else {
        input = document.createElement('input');
        input.type = 'number';
        input.step = 'any';
        if (Number.isFinite(c.min)) input.min = String(c.min);
        if (Number.isFinite(c.max)) input.max = String(c.max);
        input.addEventListener('keydown', (e) => {
          if (e.key === 'Enter') this.apply(c.name);
        });
      }
      input.id = id;
      input.className = 'control-input';
      input.name = c.name;
      const range = document.createElement('span');
      range.className = 'range';
      range.textContent = Number.isFinite(c.min) || Number.isFinite(c.max) ? `[${c.min ?? ''} .. ${c.max ?? ''}]` : '';
      const btn = document.createElement('button');
      btn.type = 'button';
      btn.className = 'apply';
      btn.textContent = 'Apply';
      btn.addEventListener('click', () => this.apply(c.name));
      const ack = document.createElement('span');
      ack.className = 'ack';
      ack.setAttribute('aria-live', 'polite');
      row.append(label, input, range, btn, ack);
      form.appendChild(row);
      this.items.set(c.name, { input, ack, touched: false });
      input.addEventListener('input', () => (this.items.get(c.name).touched = true));
    }
    container.appendChild(form);
  }

  /** Prefills inputs the user has not edited with the live register values. */
  prefill(registers) {
    for (const r of registers || []) {
      const it = this.items.get(r.name);
      if (!it || it.touched || document.activeElement === it.input) continue;
      if (typeof r.value === 'number' && Number.isFinite(r.value)) {
        const v = it.input.tagName === 'SELECT' ? String(Math.round(r.value)) : String(+r.value.toPrecision(7));
        if (it.input.value !== v) it.input.value = v;
      }
    }
  }

  setAck(name, text, state) {
    const it = this.items.get(name);
    if (!it) return;
    it.ack.textContent = text;
    it.ack.dataset.state = state;
  }

  apply(name) {
    const it = this.items.get(name);
    if (!it) return;
    const raw = it.input.value.trim();
    const value = Number(raw);
    if (raw === '' || !Number.isFinite(value)) {
      this.setAck(name, 'not a number', 'error');
      return;
    }
    const id = this.nextId++;
    if (!this.send({ type: 'write', id, name, value })) {
      this.setAck(name, 'not connected', 'error');
      return;
    }
    const timer = setTimeout(() => {
      if (this.pending.delete(id)) this.setAck(name, 'no reply from the gateway', 'error');
    }, 5000);
    this.pending.set(id, { name, value, timer });
    this.setAck(name, `sent ${value}…`, 'pending');
    it.touched = false;
  }

  /** Handles {"type":"ack","id","ok","error"}. */
  onAck(msg) {
    const p = this.pending.get(msg.id);
    if (!p) return;
    clearTimeout(p.timer);
    this.pending.delete(msg.id);
    this.acks.push({ id: msg.id, name: p.name, value: p.value, ok: !!msg.ok, error: msg.error || '' });
    if (msg.ok) this.setAck(p.name, `ok: ${p.value}`, 'ok');
    else this.setAck(p.name, msg.error || 'refused', 'error');
  }

  /** All pending writes fail when the connection drops. */
  onDisconnect() {
    for (const [id, p] of this.pending) {
      clearTimeout(p.timer);
      this.setAck(p.name, 'connection lost before the reply', 'error');
      this.pending.delete(id);
    }
  }
}
