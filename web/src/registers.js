// Live register table: the content of `hils regmap watch` (name, Modicon ref, address, type,
// raw words, decoded value, unit), one row per /api/info register entry, updated from each state
// message. Stable hooks for tests: <tr data-name="..."> with <td class="value"> (data-value holds
// the number), <td class="words"> (raw 16-bit words, decimal, as Modbus returns them), etc.

const TABLE_PREFIX = { coil: 0, discrete_input: 1, input_register: 3, holding_register: 4 };

/** Modicon reference as `hils regmap show` prints it (30003 = input register 2). */
export function modiconRef(table, address) {
  const p = TABLE_PREFIX[table];
  if (p == null || !Number.isInteger(address)) return '';
  const n = address + 1;
  return n <= 9999 ? `${p}${String(n).padStart(4, '0')}` : `${p}${String(n).padStart(5, '0')}`;
}

function td(cls, text) {
  const c = document.createElement('td');
  c.className = cls;
  c.textContent = text == null ? '' : String(text);
  return c;
}

export class RegisterTable {
  constructor(container, registers) {
    this.rows = new Map();
    const table = document.createElement('table');
    table.id = 'register-table';
    const head = document.createElement('thead');
    head.innerHTML =
      '<tr><th>name</th><th>table</th><th>ref</th><th>addr</th><th>type</th><th>access</th>' +
      '<th>words</th><th class="num">value</th><th>unit</th></tr>';
    table.appendChild(head);
    const body = document.createElement('tbody');
    for (const r of registers || []) {
      const tr = document.createElement('tr');
      tr.dataset.name = r.name;
      tr.dataset.table = r.table || '';
      tr.title = [r.description, r.signal ? `signal ${r.signal}` : '', r.min != null || r.max != null ? `range ${r.min ?? ''}..${r.max ?? ''}` : '']
        .filter(Boolean)
        .join(' | ');
      tr.append(
        td('name', r.name),
        td('table', r.table),
        td('ref', modiconRef(r.table, r.address)),
        td('address', r.address),
        td('type', r.type),
        td('access', r.access || 'R'),
        td('words', ''),
        td('value num', ''),
        td('unit', r.unit || ''),
      );
      body.appendChild(tr);
      this.rows.set(r.name, { tr, words: tr.querySelector('.words'), value: tr.querySelector('.value'), last: null });
    }
    table.appendChild(body);
    container.appendChild(table);
  }

  update(registers) {
    for (const r of registers || []) {
      const row = this.rows.get(r.name);
      if (!row) continue;
      const words = Array.isArray(r.words) ? r.words.join(' ') : '';
      const text = r.text != null ? String(r.text) : r.value == null ? '' : String(r.value);
      if (row.words.textContent !== words) row.words.textContent = words;
      if (row.value.textContent !== text) {
        row.value.textContent = text;
        if (row.last !== null) {
          // Restart the flash without a forced layout: alternate two identical animations.
          row.flip = !row.flip;
          row.tr.classList.toggle('changed-a', row.flip);
          row.tr.classList.toggle('changed-b', !row.flip);
        }
      }
      row.value.dataset.value = r.value == null ? '' : String(r.value);
      row.last = text;
    }
  }
}
