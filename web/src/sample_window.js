// The charts' data: samples over plant time t, the last `windowS` seconds of it. A sample at
// the same t as the newest one replaces it (a paused plant - lockstep without steps - is pushed
// at the same t 25 times a second; appending those would grow the arrays without end, since a
// time window never drops them). A t below the newest means the plant restarted: start over.

export class SampleWindow {
  /** nCols value columns next to t. */
  constructor(windowS, nCols) {
    this.windowS = windowS;
    this.nCols = nCols;
    this.clear();
  }

  clear() {
    this.t = [];
    this.cols = Array.from({ length: this.nCols }, () => []);
  }

  /** values: one per column (null for a gap). Returns false (and keeps nothing) for a bad t. */
  push(t, values) {
    if (!Number.isFinite(t)) return false;
    const n = this.t.length;
    if (n && t < this.t[n - 1]) this.clear();
    if (this.t.length && t === this.t[this.t.length - 1]) {
      const last = this.t.length - 1;
      this.cols.forEach((col, j) => (col[last] = values[j]));
      return true;
    }
    this.t.push(t);
    this.cols.forEach((col, j) => col.push(values[j]));
    let drop = 0;
    while (drop < this.t.length && this.t[drop] < t - this.windowS) drop++;
    if (drop > 0) {
      this.t.splice(0, drop);
      for (const col of this.cols) col.splice(0, drop);
    }
    return true;
  }
}
