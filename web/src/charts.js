// Rolling 60 s charts (uPlot) over plant time t_s. Signals arrive in SI (state message
// `signals`); conversion to edge units (kN, %, deg) happens here, for display only.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { SampleWindow } from './sample_window.js';

const WINDOW_S = 60;
const RAD2DEG = 180 / Math.PI;

const num = (v) => (typeof v === 'number' && Number.isFinite(v) ? v : null);

/** Chart definitions: series read from one state message's signals. */
const CHARTS = [
  {
    id: 'depth',
    title: 'Manifold depth vs reference (m, positive down)',
    series: [
      { label: 'manifold depth', stroke: '#1f77b4', get: (s) => num(s.manifold_depth) },
      { label: 'reference', stroke: '#2ca02c', dash: [6, 4], get: (s) => num(s.reference_depth) ?? num(s.target_depth) },
    ],
    yDir: -1,
  },
  {
    id: 'valve',
    title: 'Valve command (%)',
    series: [{ label: 'valve cmd', stroke: '#d62728', get: (s) => (num(s.valve_cmd) == null ? null : s.valve_cmd * 100) }],
  },
  {
    id: 'tension',
    title: 'Rope tension (kN)',
    series: [{ label: 'rope tension', stroke: '#9467bd', get: (s) => (num(s.rope_tension) == null ? null : s.rope_tension / 1000) }],
  },
  {
    id: 'motion',
    title: 'Vessel heave (m), roll / pitch (deg)',
    series: [
      { label: 'heave m', stroke: '#17becf', get: (s) => num(s.vessel_heave), scale: 'm' },
      { label: 'roll deg', stroke: '#ff7f0e', get: (s) => (num(s.vessel_roll) == null ? null : s.vessel_roll * RAD2DEG), scale: 'deg' },
      { label: 'pitch deg', stroke: '#8c564b', get: (s) => (num(s.vessel_pitch) == null ? null : s.vessel_pitch * RAD2DEG), scale: 'deg' },
    ],
    twoAxes: true,
  },
];

export class Charts {
  constructor(container) {
    this.container = container;
    this.samples = new SampleWindow(WINDOW_S, CHARTS.reduce((n, c) => n + c.series.length, 0));
    this.plots = [];
    this.dirty = false;
    this.lastDraw = 0;
    for (const def of CHARTS) {
      const box = document.createElement('div');
      box.className = 'chart';
      box.dataset.chart = def.id;
      container.appendChild(box);
      const scales = { x: { time: false } };
      const axes = [{ label: 'plant time (s)', size: 36 }];
      // Width of a y axis from its longest tick label (e.g. 197.105 m holding depth to a mm).
      const fit = (min) => (u, values) =>
        values ? Math.max(min, 14 + 7 * Math.max(...values.map((v) => String(v).length))) : min;
      if (def.twoAxes) {
        scales.m = { auto: true };
        scales.deg = { auto: true };
        axes.push({ scale: 'm', label: 'm', size: fit(48) });
        axes.push({ scale: 'deg', label: 'deg', side: 1, size: fit(48), grid: { show: false } });
      } else {
        scales.y = { auto: true, dir: def.yDir || 1 };
        axes.push({ scale: 'y', size: fit(56) });
      }
      const opts = {
        title: def.title,
        width: 400,
        height: 170,
        scales,
        axes,
        legend: { live: false },
        cursor: { drag: { x: false, y: false } },
        series: [
          { label: 't' },
          ...def.series.map((s) => ({
            label: s.label,
            stroke: s.stroke,
            width: 1.5,
            dash: s.dash,
            scale: def.twoAxes ? s.scale : 'y',
            points: { show: false },
            spanGaps: false,
          })),
        ],
      };
      const plot = new uPlot(opts, [[], ...def.series.map(() => [])], box);
      this.plots.push({ def, plot, box });
    }
    this.resize();
    this._ro = new ResizeObserver(() => this.resize());
    this._ro.observe(container);
  }

  resize() {
    for (const { plot, box } of this.plots) {
      const w = Math.max(200, box.clientWidth);
      plot.setSize({ width: w, height: 170 });
    }
  }

  push(t, signals) {
    const s = signals || {};
    if (this.samples.push(t, CHARTS.flatMap((def) => def.series.map((ser) => ser.get(s))))) this.dirty = true;
  }

  clear() {
    this.samples.clear();
    this.dirty = true;
  }

  /** The time column and, per chart, its series' columns (views into the sample window). */
  get t() {
    return this.samples.t;
  }

  chartColumns(i) {
    const first = CHARTS.slice(0, i).reduce((n, c) => n + c.series.length, 0);
    return this.samples.cols.slice(first, first + CHARTS[i].series.length);
  }

  /** Redraws at most every `minMs` (called from the animation loop). */
  draw(minMs = 100) {
    const now = performance.now();
    if (!this.dirty || now - this.lastDraw < minMs) return;
    this.lastDraw = now;
    this.dirty = false;
    // A fixed 60 s window ending at the newest sample (from 0 while the run is younger than that).
    const tEnd = this.t.length ? this.t[this.t.length - 1] : 0;
    const tMin = this.t.length && this.t[0] >= 0 ? Math.max(0, tEnd - WINDOW_S) : tEnd - WINDOW_S;
    const tMax = tMin + WINDOW_S;
    this.plots.forEach(({ plot }, i) => {
      plot.batch(() => {
        plot.setData([this.t, ...this.chartColumns(i)], false);
        plot.setScale('x', { min: tMin, max: tMax });
      });
    });
  }

  get points() {
    return this.t.length;
  }
}
