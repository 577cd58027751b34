// Front-end sea math against the plant's formula (sim/waves/sea.h), run with `npm test` (node's
// own test runner; no browser): the ramp, the C/S split the uniform-array shader path uses, and
// the long-crested profile the texture path samples.
import test from 'node:test';
import assert from 'node:assert/strict';
import { rampFactor, makeSea, elevation, fillShaderData } from '../src/sea.js';
import { PlantView } from '../src/scene.js';

const g = 9.81;
function jonswapLike(n, heading) {
  const comps = [];
  let seed = 7;
  const rnd = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
  for (let i = 0; i < n; i++) {
    const w = 0.35 + (i + rnd()) * 0.012;
    comps.push([0.05 + 0.02 * Math.sin(i), w, (w * w) / g, 2 * Math.PI * rnd(), heading]);
  }
  return comps;
}
// Direct sum, written out independently of sea.js.
function zeta(comps, rampS, x, y, t) {
  const r = t >= rampS || !(rampS > 0) ? 1 : t <= 0 ? 0 : 0.5 * (1 - Math.cos((Math.PI * t) / rampS));
  let z = 0;
  for (const [a, w, k, phi, b] of comps) z += a * Math.cos(w * t - k * (x * Math.cos(b) + y * Math.sin(b)) + phi);
  return r * z;
}

test('ramp: 0 at t = 0, 1/2 at T/2, 1 from T on; no ramp when T = 0', () => {
  assert.equal(rampFactor(20, 0), 0);
  assert.ok(Math.abs(rampFactor(20, 10) - 0.5) < 1e-15);
  assert.equal(rampFactor(20, 20), 1);
  assert.equal(rampFactor(0, 0), 1);
});

test('elevation equals the direct sum, short-crested, inside and after the ramp', () => {
  const comps = jonswapLike(40, 0).map((c, i) => [...c.slice(0, 4), i * 0.3]);
  const sea = makeSea({ ramp_s: 20, components: comps });
  for (const [x, y, t] of [[0, 0, 5], [10, -3, 19.9], [-250, 400, 1234.5]]) {
    assert.ok(Math.abs(elevation(sea, x, y, t) - zeta(comps, 20, x, y, t)) < 1e-12);
  }
});

test('shader data: sum C cos(th) + S sin(th) equals the direct sum', () => {
  const comps = jonswapLike(25, 1.2);
  const sea = makeSea({ ramp_s: 0, components: comps });
  const d = new Float32Array(4 * 25);
  const t = 600.25;
  fillShaderData(sea, t, d, 25);
  for (const [x, y] of [[0, 0], [33, -12], [-400, 250]]) {
    let z = 0;
    for (let i = 0; i < 25; i++) {
      const th = d[4 * i + 2] * x + d[4 * i + 3] * y;
      z += d[4 * i] * Math.cos(th) + d[4 * i + 1] * Math.sin(th);
    }
    assert.ok(Math.abs(z - zeta(comps, 0, x, y, t)) < 2e-5, `(${x}, ${y}): ${z} vs ${zeta(comps, 0, x, y, t)}`);
  }
});

test('long-crested profile: exact at its samples, within 1 % of Hs-scale near the ship', () => {
  const b = 2.6;
  const comps = jonswapLike(150, b);
  const sea = makeSea({ ramp_s: 20, components: comps });
  const N = 2048, c = 4, smax = 2500 * Math.SQRT2 + 10;
  const view = { sea, profile: { N, c, smax, dir: [Math.cos(b), Math.sin(b)], data: new Float32Array(4 * N), center: null, tex: {} } };
  const t = 1234.5, cx = 50, cy = -100;
  PlantView.prototype.fillProfile.call(view, t, cx, cy);
  const P = view.profile;
  const hs = 4 * Math.sqrt(comps.reduce((m, q) => m + (q[0] * q[0]) / 2, 0));
  let scale = 0;
  const pts = [];
  for (let q = -300; q <= 300; q += 1.37) pts.push([q, 0.4 * q - 17]);
  for (const [x, y] of pts) {
    const sl = (x - cx) * P.dir[0] + (y - cy) * P.dir[1];
    const u = Math.asinh((sl / smax) * Math.sinh(c)) / c;
    const fi = (u + 1) * 0.5 * (N - 1), i0 = Math.floor(fi), f = fi - i0;
    const z = P.data[4 * i0] * (1 - f) + P.data[4 * i0 + 4] * f;
    const ref = zeta(comps, 20, x, y, t);
    scale = Math.max(scale, Math.abs(ref));
    assert.ok(Math.abs(z - ref) < 0.01 * hs, `(${x}, ${y}): profile ${z} vs ${ref} (Hs ${hs})`);
  }
  assert.ok(scale > 0.2 * hs, `the test sea is not flat here (max ${scale}, Hs ${hs})`);
  // At a sample point the profile is the exact sum (float32 storage).
  const i = 1100, uu = -1 + (2 * i) / (N - 1), s = (smax * Math.sinh(c * uu)) / Math.sinh(c);
  const x = cx + s * P.dir[0], y = cy + s * P.dir[1];
  assert.ok(Math.abs(P.data[4 * i] - zeta(comps, 20, x, y, t)) < 1e-5);
});
