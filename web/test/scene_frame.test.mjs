// Which pushed scene frames the 3-D view draws (web/src/scene.js validSceneFrame), `npm test`.
import test from 'node:test';
import assert from 'node:assert/strict';
import { validSceneFrame } from '../src/scene.js';

const good = () => ({
  vessel: [0, 0, 0.1, 0.01, 0.02, 0],
  crane: [[-25, -6.5, 1.4], [-25, -6.5, 13.4], [-24, -6, 15], [-10, -8, 30], [5, -12, 25]],
  manifold: [5, -12, -197],
});

test('a complete, finite frame is drawn', () => {
  assert.equal(validSceneFrame(good()), true);
});

test('null (NaN or inf in the plant, per the contract) anywhere skips the frame', () => {
  for (const edit of [
    (s) => (s.vessel[3] = null),
    (s) => (s.crane[4][2] = null),
    (s) => (s.manifold[0] = null),
    (s) => (s.vessel = s.vessel.slice(0, 5)),
    (s) => (s.crane = s.crane.slice(0, 4)),
  ]) {
    const s = good();
    edit(s);
    assert.equal(validSceneFrame(s), false, JSON.stringify(s));
  }
  assert.equal(validSceneFrame(null), false);
});
