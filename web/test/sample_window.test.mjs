// The charts' sample window (web/src/sample_window.js), run with `npm test`.
import test from 'node:test';
import assert from 'node:assert/strict';
import { SampleWindow } from '../src/sample_window.js';

test('a paused plant (same t pushed again and again) keeps one sample, the newest', () => {
  const w = new SampleWindow(60, 2);
  w.push(10, [1, 2]);
  for (let i = 0; i < 25 * 3600; i++) w.push(12.5, [i, -i]); // an hour paused at 25 Hz
  assert.deepEqual(w.t, [10, 12.5]);
  assert.deepEqual(w.cols, [[1, 25 * 3600 - 1], [2, -(25 * 3600 - 1)]]);
});

test('keeps the last windowS seconds of plant time, every column alike', () => {
  const w = new SampleWindow(60, 1);
  for (let k = 0; k <= 100 * 25; k++) w.push(k / 25, [k]); // 100 s at 25 samples/s
  assert.equal(w.t[0], 40);
  assert.equal(w.t.at(-1), 100);
  assert.equal(w.t.length, 60 * 25 + 1);
  assert.equal(w.cols[0].length, w.t.length);
  assert.equal(w.cols[0][0], 40 * 25);
});

test('a restarted plant (t back to 0) starts over; a bad t is ignored', () => {
  const w = new SampleWindow(60, 1);
  w.push(30, [1]);
  w.push(31, [2]);
  assert.equal(w.push(NaN, [3]), false);
  assert.equal(w.push(null, [3]), false);
  w.push(0, [4]);
  assert.deepEqual(w.t, [0]);
  assert.deepEqual(w.cols, [[4]]);
});
