// The plant's own sea, zeta(x, y, t) = r(t) sum a cos(w t - k (x cos b + y sin b) + phi)
// (sim/waves/sea.h), split so the vertex shader needs one vec4 per component:
//   a cos(w t + phi - theta) = C cos(theta) + S sin(theta),  theta = kx x + ky y,
//   C = r a cos(w t + phi), S = r a sin(w t + phi), (kx, ky) = k (cos b, sin b).
// C and S are computed here in double precision once per frame, so a long run (large w t) does
// not lose phase in the shader's float32.

/** Start ramp r(t) = (1 - cos(pi t / T)) / 2 for t < T, else 1 (T = 0: no ramp). */
export function rampFactor(rampS, tS) {
  if (!(rampS > 0) || tS >= rampS) return 1;
  if (tS <= 0) return 0;
  return 0.5 * (1 - Math.cos((Math.PI * tS) / rampS));
}

/**
 * Parses /api/info scene.sea into a Sea: components sorted by amplitude (largest first), so a
 * GPU with too few uniforms drops the smallest ones (see WaveShaderData.count).
 */
export function makeSea(seaInfo) {
  const comps = [];
  for (const c of (seaInfo && seaInfo.components) || []) {
    if (!Array.isArray(c) || c.length < 5) continue;
    const [a, w, k, phi, b] = c.map(Number);
    if (![a, w, k, phi, b].every(Number.isFinite)) continue;
    comps.push({ a, w, k, phi, b, kx: k * Math.cos(b), ky: k * Math.sin(b) });
  }
  comps.sort((p, q) => Math.abs(q.a) - Math.abs(p.a));
  return { ramp_s: Number((seaInfo && seaInfo.ramp_s) || 0), comps };
}

/** Elevation at (x, y) plant frame, time t (CPU reference, all components). */
export function elevation(sea, x, y, t) {
  const r = rampFactor(sea.ramp_s, t);
  let z = 0;
  for (const c of sea.comps) z += c.a * Math.cos(c.w * t - (c.kx * x + c.ky * y) + c.phi);
  return r * z;
}

/** Fills out (Float32Array of 4 * n) with [C, S, kx, ky] per component at time t. */
export function fillShaderData(sea, t, out, n) {
  const r = rampFactor(sea.ramp_s, t);
  for (let i = 0; i < n; i++) {
    const c = sea.comps[i];
    const ph = c.w * t + c.phi;
    out[4 * i] = r * c.a * Math.cos(ph);
    out[4 * i + 1] = r * c.a * Math.sin(ph);
    out[4 * i + 2] = c.kx;
    out[4 * i + 3] = c.ky;
  }
}
