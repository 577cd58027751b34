// Development stand-in for `hils gateway --http`: serves the built front end and emits
// contract-shaped data (docs/web_view.md): /api/info, /api/state, WebSocket /ws state pushes at
// 25 Hz, write/ack control messages. A regular beam sea, a vessel rocking on it, crane points
// carried by the vessel, a manifold holding ~197 m below. Not the plant: plausible numbers only.
//
//   node web/dev/mock_server.mjs [--root build-h2/web] [--port 8080] [--control] [--no-scene]
//                                [--jonswap] [--rate 1] [--start 30]
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { WebSocketServer } from 'ws';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const opt = (name, def) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : def;
};
const flag = (name) => args.includes(name);
const root = path.resolve(opt('--root', path.join(here, '..', '..', 'build-h2', 'web')));
const port = Number(opt('--port', 8080));
const host = opt('--host', '127.0.0.1');
const control = flag('--control');
const noScene = flag('--no-scene');
const rate = Number(opt('--rate', 1));
const t0Plant = Number(opt('--start', 30));
const pushHz = 25;
const g = 9.81;

// --- sea -----------------------------------------------------------------------------------
function regularSea() {
  const T = 10, H = 1.0, w = (2 * Math.PI) / T;
  return [[H / 2, w, (w * w) / g, 0, Math.PI / 2]];
}
function jonswapSea(n = 150, hs = 2.5, tp = 9, gamma = 3.3, heading = (150 * Math.PI) / 180) {
  const wp = (2 * Math.PI) / tp, w0 = 0.5 * wp, w1 = 4 * wp, dw = (w1 - w0) / n;
  let seed = 12345;
  const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const ag = 1 - 0.287 * Math.log(gamma);
  const comps = [];
  for (let i = 0; i < n; i++) {
    const w = w0 + (i + rnd()) * dw;
    const sigma = w <= wp ? 0.07 : 0.09;
    const S = ag * (5 / 16) * hs * hs * wp ** 4 * w ** -5 * Math.exp(-1.25 * (w / wp) ** -4) * gamma ** Math.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2);
    comps.push([Math.sqrt(2 * S * dw), w, (w * w) / g, 2 * Math.PI * rnd(), heading]);
  }
  return comps;
}
const comps = flag('--jonswap') ? jonswapSea() : regularSea();
const rampS = 20;
const ramp = (t) => (t >= rampS ? 1 : t <= 0 ? 0 : 0.5 * (1 - Math.cos((Math.PI * t) / rampS)));
function zeta(x, y, t) {
  let z = 0;
  for (const [a, w, k, phi, b] of comps) z += a * Math.cos(w * t - k * (x * Math.cos(b) + y * Math.sin(b)) + phi);
  return ramp(t) * z;
}

// --- register map (the default map's value entries, enough for the table) -----------------
const REG = [
  ['sim_time', 'input_register', 0, 'REAL', 's', 'R', 'sim_time'],
  ['manifold_depth', 'input_register', 2, 'REAL', 'm', 'R', 'manifold_depth', -50, 500],
  ['manifold_velocity', 'input_register', 4, 'REAL', 'm/s', 'R', 'manifold_velocity', -10, 10],
  ['vessel_heave', 'input_register', 6, 'REAL', 'm', 'R', 'vessel_heave', -20, 20],
  ['vessel_roll', 'input_register', 8, 'REAL', 'deg', 'R', 'vessel_roll', -45, 45],
  ['vessel_pitch', 'input_register', 10, 'REAL', 'deg', 'R', 'vessel_pitch', -45, 45],
  ['tip_heave', 'input_register', 12, 'REAL', 'm', 'R', 'tip_heave', -20, 20],
  ['tip_heave_velocity', 'input_register', 14, 'REAL', 'm/s', 'R', 'tip_heave_velocity', -20, 20],
  ['rope_payout', 'input_register', 16, 'REAL', 'm', 'R', 'rope_payout', 0, 1000],
  ['rope_tension', 'input_register', 18, 'REAL', 'kN', 'R', 'rope_tension', 0, 20000],
  ['winch_speed', 'input_register', 20, 'REAL', 'm/s', 'R', 'winch_speed', -5, 5],
  ['wave_elevation', 'input_register', 22, 'REAL', 'm', 'R', 'wave_elevation', -20, 20],
  ['load_pressure', 'input_register', 24, 'REAL', 'bar', 'R', 'load_pressure', -500, 500],
  ['sample_id', 'input_register', 26, 'UDINT', '', 'R', 'sample_id'],
  ['plant_status', 'input_register', 28, 'UINT', '', 'R', 'plant_status'],
  ['valve_cmd_applied', 'input_register', 30, 'REAL', '%', 'R', 'valve_cmd', -100, 100],
  ['target_depth', 'holding_register', 0, 'REAL', 'm', 'RW', 'target_depth', 0, 400],
  ['lowering_speed', 'holding_register', 2, 'REAL', 'm/s', 'RW', 'lowering_speed', 0, 2],
  ['valve_cmd', 'holding_register', 4, 'REAL', '%', 'RW', 'valve_cmd', -100, 100],
  ['plc_heartbeat', 'holding_register', 6, 'UINT', '', 'RW', 'plc_heartbeat'],
  ['ahc_mode', 'holding_register', 7, 'UINT', '', 'RW', 'ahc_mode', 0, 2],
  ['sample_id_echo', 'holding_register', 8, 'UDINT', '', 'RW', 'sample_id_echo'],
  ['step_request', 'holding_register', 10, 'UINT', '', 'RW', 'step_request'],
].map(([name, table, address, type, unit, access, signal, min, max]) => ({
  name, table, address, type, unit, access, signal, ...(min != null ? { min, max } : {}), description: `${signal} (mock)`,
}));
const EDGE = { vessel_roll: 180 / Math.PI, vessel_pitch: 180 / Math.PI, rope_tension: 1e-3, valve_cmd: 100, load_pressure: 1e-5 };

function words(type, v) {
  if (type === 'REAL') {
    const b = Buffer.alloc(4);
    b.writeFloatBE(v);
    return [b.readUInt16BE(0), b.readUInt16BE(2)];
  }
  if (type === 'UDINT') {
    const u = Math.max(0, Math.round(v)) >>> 0;
    return [u >>> 16, u & 0xffff];
  }
  return [Math.round(v) & 0xffff];
}

// --- plant stand-in --------------------------------------------------------------------------
const ops = { target_depth: 197.1, lowering_speed: 0, ahc_mode: 0 };
const hull = { length_m: 85.25, beam_m: 18, depth_m: 7.4, draft_m: 6.0 };
// Crane points in the vessel frame: pedestal base, pedestal top, boom foot, knuckle, tip.
// (case 1-3's set-up, as the real plant reports it at rest)
const craneBody = [[-25, -6.5, 1.4], [-25, -6.5, 13.4], [-25, -8.0, 13.4], [-25, -11.82, 35.07], [-25, -17.29, 20.03]];

function rot([r, p, y], [x0, y0, z0]) {
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const cr = Math.cos(r), sr = Math.sin(r), cp = Math.cos(p), sp = Math.sin(p), cy = Math.cos(y), sy = Math.sin(y);
  const x1 = x0, y1 = cr * y0 - sr * z0, z1 = sr * y0 + cr * z0;
  const x2 = cp * x1 + sp * z1, y2 = y1, z2 = -sp * x1 + cp * z1;
  return [cy * x2 - sy * y2, sy * x2 + cy * y2, z2];
}

let steps = 0;
let seq = 0;
let heartbeat = 0;
const wallStart = Date.now();
const eventLog = [];
let pendingEvents = [];
function logEvent(kind, message) {
  const ev = { t_s: plantTime(), wall: new Date().toISOString().replace(/\.\d+Z$/, 'Z'), kind, message };
  eventLog.push(ev);
  if (eventLog.length > 500) eventLog.shift();
  pendingEvents.push(ev);
}
const plantTime = () => t0Plant + ((Date.now() - wallStart) / 1000) * rate;

function state(t) {
  const w = comps[0][1];
  const r = ramp(t);
  const heave = zeta(0, 0, t) * 0.9;
  const roll = r * 0.035 * Math.sin(w * t);
  const pitch = r * 0.004 * Math.sin(w * t + 1);
  const yaw = 0.002 * Math.sin(0.05 * t);
  const O = [0.05 * Math.sin(0.02 * t), 0.1 * Math.sin(0.03 * t), heave];
  const crane = craneBody.map((p) => {
    const q = rot([roll, pitch, yaw], p);
    return [q[0] + O[0], q[1] + O[1], q[2] + O[2]];
  });
  const tip = crane[4];
  const ref = ops.target_depth;
  const err = ops.ahc_mode === 2 ? 0.5 * (tip[2] - craneBody[4][2]) : 0.01 * Math.sin(2 * w * t);
  const depth = ref - err;
  const manifold = [tip[0], tip[1], -depth];
  const valve = ops.ahc_mode === 2 ? 0 : -0.3 * Math.cos(w * t) * r;
  const sig = {
    sim_time: t, manifold_depth: depth, manifold_velocity: 0.01 * 2 * w * Math.cos(2 * w * t), target_depth: ops.target_depth,
    lowering_speed: ops.lowering_speed, valve_cmd: valve, vessel_heave: heave, vessel_roll: roll, vessel_pitch: pitch,
    tip_heave: tip[2] - craneBody[4][2], tip_heave_velocity: 0, rope_payout: tip[2] + depth + 3, rope_tension: 1.49e6 + 4e4 * Math.sin(w * t),
    winch_speed: valve * 3, plant_status: 1, plc_heartbeat: heartbeat, sample_id: steps, sample_id_echo: steps - 10, step_request: 0,
    wave_elevation: zeta(O[0], O[1], t), load_pressure: 1.2e7, ahc_mode: ops.ahc_mode, reference_depth: ref,
  };
  const registers = REG.map((e) => {
    const v = (sig[e.signal] ?? 0) * (EDGE[e.signal] ?? 1);
    const value = e.type === 'REAL' ? Math.fround(v) : Math.round(v);
    return { name: e.name, words: words(e.type, v), value, text: e.type === 'REAL' ? value.toFixed(3) : String(value) };
  });
  return {
    type: 'state', seq: ++seq, t_s: t, steps,
    signals: sig,
    scene: noScene ? null : { vessel: [...O, roll, pitch, yaw], crane, manifold },
    registers,
    status: { modbus_clients: 0, web_clients: wss ? wss.clients.size : 0, safe_state: false, plant_status: 1 },
    events: [],
  };
}

const info = {
  version: 1, scenario: flag('--jonswap') ? 'mock_jonswap' : 'mock_case_1-3', clock: 'realtime', step_s: 0.001,
  modbus: '127.0.0.1:1502', push_hz: pushHz, control,
  scene: noScene ? null : {
    hull,
    crane: { slew_rad: -1.5708, lower_arm_rad: 1.396, upper_arm_rad: -1.2217, pedestal_radius_m: 2.5 },
    manifold: { length_m: 20.3, width_m: 15.0, height_m: 6.1 },
    sea: { ramp_s: rampS, components: comps },
  },
  registers: REG,
  controls: control
    ? [
        { name: 'target_depth', unit: 'm', min: 0, max: 400 },
        { name: 'lowering_speed', unit: 'm/s', min: 0, max: 2 },
        { name: 'ahc_mode', unit: '', min: 0, max: 2 },
      ]
    : [],
};

// --- HTTP ------------------------------------------------------------------------------------
const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css', '.svg': 'image/svg+xml', '.png': 'image/png', '.json': 'application/json' };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://localhost');
  if (url.pathname === '/api/info') return json(res, info);
  if (url.pathname === '/api/state') return json(res, state(plantTime()));
  let decoded;
  try {
    decoded = decodeURIComponent(url.pathname);
  } catch {
    res.writeHead(400, { 'Content-Type': 'text/plain' }); // a bad % escape threw out of the handler
    return res.end('bad path\n');
  }
  let p = path.normalize(decoded).replace(/^(\.\.[/\\])+/, '');
  if (p === '/' || p === '') p = '/index.html';
  const file = path.join(root, p);
  if (!file.startsWith(root)) return notFound(res);
  fs.readFile(file, (err, data) => {
    if (err) return notFound(res);
    res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream', 'Cache-Control': 'no-cache' });
    res.end(data);
  });
});
function json(res, obj) {
  res.writeHead(200, { 'Content-Type': 'application/json', 'Cache-Control': 'no-store' });
  res.end(JSON.stringify(obj));
}
function notFound(res) {
  res.writeHead(404, { 'Content-Type': 'text/plain' });
  res.end('not found\n');
}

const wss = new WebSocketServer({ server, path: '/ws' });
wss.on('connection', (sock, req) => {
  logEvent('connect', `web client ${req.socket.remoteAddress}:${req.socket.remotePort} connected`);
  sock.needsBacklog = true;
  sock.on('message', (data) => {
    let m;
    try {
      m = JSON.parse(String(data));
    } catch {
      return;
    }
    if (m.type !== 'write') return;
    const reply = (ok, error) => sock.send(JSON.stringify({ type: 'ack', id: m.id, ok, ...(ok ? {} : { error }) }));
    const e = REG.find((r) => r.name === m.name);
    let error = null;
    if (!control) error = 'read-only view (start the gateway with --http-control)';
    else if (!e) error = `unknown register '${m.name}'`;
    else if (e.access !== 'RW') error = `exception 02: ${m.name} is read-only`;
    else if (typeof m.value !== 'number' || !Number.isFinite(m.value)) error = 'exception 03: value is not a finite number';
    else if ((e.min != null && m.value < e.min) || (e.max != null && m.value > e.max)) error = `exception 03: ${m.name} ${m.value} outside [${e.min}, ${e.max}] ${e.unit}`;
    if (error) {
      logEvent('refused', `web write ${m.name}=${m.value}: ${error}`);
      return reply(false, error);
    }
    ops[m.name] = m.value;
    logEvent('web_write', `web write ${m.name}=${m.value}`);
    reply(true);
  });
  sock.on('close', () => logEvent('disconnect', 'web client disconnected'));
});

setInterval(() => {
  steps += Math.round((1000 / pushHz) * rate);
  heartbeat = (heartbeat + 1) & 0xffff;
  const s = state(plantTime());
  const fresh = pendingEvents;
  pendingEvents = [];
  for (const c of wss.clients) {
    if (c.readyState !== 1) continue;
    const evs = c.needsBacklog ? eventLog.slice(-50) : fresh;
    c.needsBacklog = false;
    c.send(JSON.stringify({ ...s, events: evs }));
  }
}, 1000 / pushHz);

server.listen(port, host, () => {
  console.log(`mock gateway on http://${host}:${port}/ serving ${root}${control ? ' (control)' : ''}${noScene ? ' (no scene)' : ''}`);
});
