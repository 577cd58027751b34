// AHC-HILS live web view: loads /api/info, then follows the gateway's WebSocket /ws state pushes
// (contract: docs/web_view.md). Everything is relative to the page's own origin (no CDN).
import './style.css';
import { Charts } from './charts.js';
import { RegisterTable } from './registers.js';
import { EventList } from './events.js';
import { Controls } from './controls.js';

const $ = (sel) => document.querySelector(sel);

/** Test hooks (docs/web_view.md, front end). */
const view = {
  stateCount: 0,
  lastState: null,
  info: null,
  fps: 0,
  sceneReady: false,
  sceneNull: false,
  connected: false,
  reconnects: 0,
  webglError: null,
  glRenderer: null,
  acks: [],
  canvasStats: () => (plantView ? plantView.canvasStats() : null),
  seaElevation: (x, y, t) => (plantView ? plantView.elevation(x, y, t) : null),
  setView: (name) => plantView && plantView.setView(name),
  displayTime: () => (plantView ? plantView.tDisplay : null),
  /** ROV inset in drawing-buffer pixels, GL origin bottom-left: {x, y, w, h} (null before). */
  get rovRect() {
    return plantView && plantView.rovRect ? { ...plantView.rovRect } : null;
  },
};
window.hilsView = view;

let plantView = null;
let charts = null;
let regTable = null;
let controls = null;
let ws = null;
let backoffMs = 500;
const events = new EventList($('#events'));
const pushTimes = [];

function apiUrl(path) {
  return new URL(path, document.baseURI).toString();
}

function wsUrl() {
  const u = new URL('ws', document.baseURI);
  u.protocol = u.protocol === 'https:' ? 'wss:' : 'ws:';
  return u.toString();
}

async function fetchInfo() {
  const r = await fetch(apiUrl('api/info'), { cache: 'no-store' });
  if (!r.ok) throw new Error(`/api/info: HTTP ${r.status}`);
  return r.json();
}

function infoKey(info) {
  return JSON.stringify([info.scenario, info.control, info.controls, info.registers, info.scene]);
}

function setConn(state, text) {
  const el = $('#conn-status');
  el.dataset.state = state;
  el.textContent = text;
}

async function initScene(info) {
  const msg = $('#scene-message');
  if (!info.scene) {
    view.sceneNull = true;
    $('#view3d').classList.add('no-scene');
    $('#scene-help').hidden = true;
    msg.hidden = false;
    msg.textContent = 'This plant has no scene geometry (scene is null): no 3-D view. Charts, registers and events still update.';
    return;
  }
  try {
    const { PlantView } = await import('./scene.js');
    plantView = new PlantView($('#scene-container'), info.scene);
    view.glRenderer = plantView.glRenderer;
    view.seaComponents = plantView.sea.comps.length;
    view.seaComponentsDrawn = plantView.nComps;
    const bar = $('#view-buttons');
    bar.hidden = false;
    bar.addEventListener('click', (e) => {
      const v = e.target.closest('button')?.dataset.view;
      if (!v) return;
      if (v === 'rov') {
        plantView.rovEnabled = !plantView.rovEnabled;
      } else plantView.setView(v);
    });
  } catch (e) {
    view.webglError = String((e && e.message) || e);
    $('#scene-help').hidden = true;
    msg.hidden = false;
    msg.textContent = `3-D view unavailable: ${view.webglError}`;
    plantView = null;
  }
}

function renderStatus(msg) {
  const s = msg.status || {};
  const bits = Number(s.plant_status ?? msg.signals?.plant_status ?? 0);
  const flags = [];
  if (bits & 1) flags.push('running');
  if (bits & 2) flags.push('rope slack');
  if (bits & 4) flags.push('winch at limit');
  if (bits & 8) flags.push('SAFE STATE');
  if (bits & 16) flags.push('NUMERIC FAULT');
  const rows = [
    ['modbus clients', s.modbus_clients ?? '-'],
    ['web clients', s.web_clients ?? '-'],
    ['safe state', s.safe_state ? 'YES' : 'no', s.safe_state],
    ['plant status', `${bits} (${flags.join(', ') || 'stopped'})`, (bits & 24) !== 0],
    ['plant steps', msg.steps ?? '-'],
    ['AHC mode', modeText(msg.signals?.ahc_mode)],
  ];
  const dl = $('#status');
  if (dl.childElementCount !== rows.length * 2) {
    dl.innerHTML = '';
    for (const [k] of rows) {
      const dt = document.createElement('dt');
      dt.textContent = k;
      const dd = document.createElement('dd');
      dd.dataset.key = k.replace(/ /g, '_');
      dl.append(dt, dd);
    }
  }
  const dds = dl.querySelectorAll('dd');
  rows.forEach(([, v, bad], i) => {
    const t = String(v);
    if (dds[i].textContent !== t) dds[i].textContent = t;
    dds[i].classList.toggle('bad', !!bad);
  });
}

function modeText(m) {
  if (!Number.isFinite(m)) return '-';
  return ['0 AHC (feed-forward + PID)', '1 paper (PID only)', '2 off'][Math.round(m)] ?? String(m);
}

function onState(msg) {
  view.stateCount++;
  view.lastState = msg;
  const now = performance.now();
  pushTimes.push(now);
  while (pushTimes.length && pushTimes[0] < now - 2000) pushTimes.shift();
  if (plantView && msg.scene) plantView.push(msg);
  charts.push(msg.t_s, msg.signals);
  regTable.update(msg.registers);
  if (controls) controls.prefill(msg.registers);
  for (const ev of msg.events || []) events.add(ev, 'gateway');
  $('#plant-time').textContent = `t = ${Number(msg.t_s).toFixed(2)} s`;
  $('#seq').textContent = `seq ${msg.seq}`;
  renderStatus(msg);
}

function connect() {
  setConn('connecting', 'connecting…');
  let sock;
  try {
    sock = new WebSocket(wsUrl());
  } catch (e) {
    scheduleReconnect(String(e));
    return;
  }
  ws = sock;
  sock.onopen = () => {
    backoffMs = 500;
    view.connected = true;
    setConn('connected', 'WS connected');
    events.page('ws', `connected to ${wsUrl()}`);
  };
  sock.onmessage = (e) => {
    let msg;
    try {
      msg = JSON.parse(e.data);
    } catch {
      events.page('error', 'unparsable message from the gateway');
      return;
    }
    if (msg.type === 'state') onState(msg);
    else if (msg.type === 'ack') {
      if (controls) controls.onAck(msg);
      view.acks.push(msg);
    } else if (msg.type === 'error') events.page('error', msg.error || msg.message || 'error');
  };
  sock.onclose = (e) => {
    if (ws !== sock) return;
    ws = null;
    const was = view.connected;
    view.connected = false;
    if (controls) controls.onDisconnect();
    if (was) events.page('disconnected', `WebSocket closed (code ${e.code})`);
    scheduleReconnect();
  };
  sock.onerror = () => {};
}

function scheduleReconnect() {
  setConn('disconnected', `WS disconnected, retry in ${(backoffMs / 1000).toFixed(1)} s`);
  const delay = backoffMs;
  backoffMs = Math.min(backoffMs * 2, 5000);
  setTimeout(async () => {
    view.reconnects++;
    // A different gateway (other scenario or map) behind the same address: start over.
    try {
      const info = await fetchInfo();
      if (view.info && infoKey(info) !== infoKey(view.info)) {
        location.reload();
        return;
      }
    } catch {
      scheduleReconnect();
      return;
    }
    connect();
  }, delay);
}

function send(obj) {
  if (!ws || ws.readyState !== WebSocket.OPEN) return false;
  ws.send(JSON.stringify(obj));
  return true;
}

function loop() {
  let last = performance.now();
  let frames = 0;
  let t0 = last;
  const frame = (now) => {
    const dt = Math.min(0.25, Math.max(0, (now - last) / 1000));
    last = now;
    if (plantView) {
      try {
        if (plantView.render(dt)) view.sceneReady = true;
        const rect = plantView.rovRectCss;
        const label = $('#rov-label');
        const frameEl = $('#rov-frame');
        const on = !!(rect && plantView.rovEnabled);
        label.hidden = !on;
        frameEl.hidden = !on;
        if (on) {
          label.style.setProperty('--rov-h', `${rect.h}px`);
          const ch = plantView.canvas.clientHeight;
          Object.assign(frameEl.style, { left: `${rect.x}px`, top: `${ch - rect.y - rect.h}px`, width: `${rect.w}px`, height: `${rect.h}px` });
        }
      } catch (e) {
        view.webglError = String((e && e.message) || e);
      }
    }
    charts.draw(100);
    frames++;
    if (now - t0 >= 1000) {
      view.fps = plantView ? Math.round(plantView.fps * 10) / 10 : Math.round((frames * 10000) / (now - t0)) / 10;
      const pushHz = pushTimes.length > 1 ? ((pushTimes.length - 1) * 1000) / (pushTimes[pushTimes.length - 1] - pushTimes[0]) : 0;
      const rate = plantView ? ` · plant ×${plantView.rate.toFixed(2)}` : '';
      $('#rates').textContent = `${pushHz.toFixed(1)} push/s · ${view.fps.toFixed(0)} fps${rate}`;
      frames = 0;
      t0 = now;
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

async function start() {
  let info = null;
  while (!info) {
    try {
      info = await fetchInfo();
    } catch (e) {
      setConn('disconnected', `no gateway (${e.message}); retrying`);
      await new Promise((r) => setTimeout(r, 2000));
    }
  }
  view.info = info;
  $('#scenario').textContent = info.scenario || '-';
  $('#clock').textContent = `${info.clock || '?'} · ${info.push_hz ?? '?'} Hz push${info.modbus ? ` · modbus ${info.modbus}` : ''}`;
  document.title = `AHC-HILS ${info.scenario || ''} live view`;
  charts = new Charts($('#charts'));
  regTable = new RegisterTable($('#registers'), info.registers || []);
  const slot = $('#controls-slot');
  if (info.control && Array.isArray(info.controls) && info.controls.length) {
    const sec = document.createElement('div');
    sec.id = 'controls';
    sec.innerHTML = '<h2>Operator controls</h2>';
    slot.appendChild(sec);
    controls = new Controls(sec, info.controls, send);
  } else {
    const p = document.createElement('p');
    p.className = 'readonly-note';
    p.textContent = 'Read-only view (start the gateway with --http-control for operator controls).';
    slot.appendChild(p);
  }
  await initScene(info);
  loop();
  connect();
}

start();
