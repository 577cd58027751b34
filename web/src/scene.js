// 3-D view of the plant: sea (vertex shader over the plant's own wave components), vessel hull,
// crane from its five world points, rope, manifold, and an "ROV view" inset near the manifold.
//
// Frames. Everything is built in the plant's world frame (x forward/bow at rest, y port, z up,
// origin O midship at the still waterline) inside one group, `plant`, rotated -90 deg about
// three.js X, which maps (x, y, z)_plant to (x, z, -y)_three. The vessel group is posed by
// scene.vessel = [x, y, z, roll, pitch, yaw] with the ship convention R = Rz(yaw) Ry(pitch)
// Rx(roll) (three.js Euler order 'ZYX'), so a point p of the vessel frame is at
// O + R p in the world. The crane, rope and manifold come as world points and are drawn as given
// (they are not children of the vessel), so a pose convention mismatch would show as the crane
// standing off the deck.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { fillShaderData, makeSea, elevation, rampFactor } from './sea.js';

const SKY = new THREE.Color(0xa9c6dc);
const DEEP = new THREE.Color(0x0b2f44);
const CRANE_YELLOW = 0xf2b705;

const seaVertex = /* glsl */ `
#define MAXC __MAXC__
uniform vec2 uOffset;
#ifdef PROFILE
uniform sampler2D uProfile;
uniform vec2 uDir;
uniform float uSmax, uC, uSinhC;
uniform int uN;
#else
uniform vec4 uWave[MAXC];
uniform int uCount;
#endif
varying vec3 vWorldPos;
varying vec3 vNormalW;
#include <fog_pars_vertex>
void main() {
  vec2 p = position.xy + uOffset;
  float z = 0.0, dx = 0.0, dy = 0.0;
#ifdef PROFILE
  // Long-crested sea: zeta depends on s = (p - grid centre) . dir only; the profile f(s), f'(s)
  // is sampled (sinh-spaced, fine near the ship) from all components every frame on the CPU.
  float sl = dot(position.xy, uDir);
  float u = asinh(clamp(sl / uSmax, -1.0, 1.0) * uSinhC) / uC;
  float fi = clamp((u + 1.0) * 0.5 * float(uN - 1), 0.0, float(uN - 1) - 0.001);
  int i0 = int(floor(fi));
  vec2 fv = mix(texelFetch(uProfile, ivec2(i0, 0), 0).rg, texelFetch(uProfile, ivec2(i0 + 1, 0), 0).rg, fi - float(i0));
  z = fv.x;
  dx = fv.y * uDir.x;
  dy = fv.y * uDir.y;
#else
  for (int i = 0; i < MAXC; i++) {
    if (i >= uCount) break;
    vec4 w = uWave[i];
    float th = w.z * p.x + w.w * p.y;
    float c = cos(th), s = sin(th);
    z += w.x * c + w.y * s;
    float d = w.y * c - w.x * s;
    dx += w.z * d;
    dy += w.w * d;
  }
#endif
  vec4 wp = modelMatrix * vec4(position.xy, z, 1.0);
  vWorldPos = wp.xyz;
  vNormalW = normalize(mat3(modelMatrix) * vec3(-dx, -dy, 1.0));
  vec4 mvPosition = viewMatrix * wp;
  gl_Position = projectionMatrix * mvPosition;
  #include <fog_vertex>
}
`;

const seaFragment = /* glsl */ `
uniform vec3 uSunDir;
uniform vec3 uDeep;
uniform vec3 uShallow;
uniform vec3 uSky;
uniform float uOpacity;
varying vec3 vWorldPos;
varying vec3 vNormalW;
#include <fog_pars_fragment>
void main() {
  vec3 n = normalize(vNormalW);
  vec3 v = normalize(cameraPosition - vWorldPos);
  vec3 col;
  float alpha = uOpacity;
  if (gl_FrontFacing) {
    float fres = 0.04 + 0.96 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    float diff = max(dot(n, uSunDir), 0.0);
    vec3 water = mix(uDeep, uShallow, 0.35 + 0.45 * diff);
    vec3 h = normalize(uSunDir + v);
    float spec = pow(max(dot(n, h), 0.0), 120.0);
    col = mix(water, uSky, fres) + vec3(1.0, 0.97, 0.9) * spec * 0.8;
  } else {
    // Seen from below: the bright underside of the surface.
    float up = max(dot(-n, -v), 0.0);
    col = mix(uDeep, uShallow * 1.3, 0.5 + 0.5 * up);
    alpha = 0.75;
  }
  gl_FragColor = vec4(col, alpha);
  #include <fog_fragment>
  // From below, keep the bright surface readable through the water fog (a horizon for the
  // under-water views).
  if (!gl_FrontFacing) gl_FragColor.rgb = mix(gl_FragColor.rgb, col, 0.6);
}
`;

/** Non-uniform axis: fine near the ship, coarse far out: x = S sinh(c u) / sinh(c), u in [-1, 1]. */
function stretchedAxis(n, half, c) {
  const out = new Float32Array(n + 1);
  for (let i = 0; i <= n; i++) {
    const u = -1 + (2 * i) / n;
    out[i] = (half * Math.sinh(c * u)) / Math.sinh(c);
  }
  return out;
}

function seaGeometry(n, half) {
  const ax = stretchedAxis(n, half, 4.0);
  const pos = new Float32Array((n + 1) * (n + 1) * 3);
  let k = 0;
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      pos[k++] = ax[i];
      pos[k++] = ax[j];
      pos[k++] = 0;
    }
  }
  const idx = [];
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      idx.push(a, b, d, a, d, c);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setIndex(idx);
  g.boundingSphere = new THREE.Sphere(new THREE.Vector3(), half * 1.5);
  return g;
}

/** Plan outline of a simple ship (x fwd, y port): transom stern, parallel body, pointed bow. */
function hullShape(L, B) {
  const s = new THREE.Shape();
  const xs = -L / 2, xb = L / 2, xp = L / 2 - 0.3 * L, hb = B / 2;
  s.moveTo(xs, -hb * 0.92);
  s.quadraticCurveTo(xs, -hb, xs + 2, -hb);
  s.lineTo(xp, -hb);
  s.quadraticCurveTo(xb - 0.05 * L, -hb * 0.95, xb, 0);
  s.quadraticCurveTo(xb - 0.05 * L, hb * 0.95, xp, hb);
  s.lineTo(xs + 2, hb);
  s.quadraticCurveTo(xs, hb, xs, hb * 0.92);
  s.closePath();
  return s;
}

function extrudeZ(shape, z0, z1, materials) {
  const g = new THREE.ExtrudeGeometry(shape, { depth: z1 - z0, bevelEnabled: false, curveSegments: 10 });
  g.translate(0, 0, z0);
  return new THREE.Mesh(g, materials);
}

function buildVessel(hull) {
  const L = hull.length_m || 80, B = hull.beam_m || 18, D = hull.depth_m || 7, T = hull.draft_m ?? D * 0.8;
  const free = Math.max(D - T, 0.5);
  const g = new THREE.Group();
  g.name = 'vessel';
  const shape = hullShape(L, B);
  const bottomMat = new THREE.MeshStandardMaterial({ color: 0x8e2a22, roughness: 0.8 });
  const sideMat = new THREE.MeshStandardMaterial({ color: 0x1d3557, roughness: 0.6 });
  const deckMat = new THREE.MeshStandardMaterial({ color: 0x6b7075, roughness: 0.9 });
  g.add(extrudeZ(shape, -T, 0, [bottomMat, bottomMat]));
  g.add(extrudeZ(shape, 0, free, [deckMat, sideMat]));
  // Bulwark-ish band of the side colour a little above the deck at the bow half.
  const white = new THREE.MeshStandardMaterial({ color: 0xf1f1ee, roughness: 0.5 });
  const glass = new THREE.MeshStandardMaterial({ color: 0x22313f, roughness: 0.2, metalness: 0.3 });
  // Accommodation forward (OSV layout: open work deck aft, where the crane stands).
  const hx0 = 0.12 * L, hx1 = 0.34 * L;
  const house = new THREE.Mesh(new THREE.BoxGeometry(hx1 - hx0, 0.78 * B, 7.5), white);
  house.position.set((hx0 + hx1) / 2, 0, free + 3.75);
  g.add(house);
  const bridge = new THREE.Mesh(new THREE.BoxGeometry((hx1 - hx0) * 0.6, 0.9 * B, 3.2), white);
  bridge.position.set(hx1 - (hx1 - hx0) * 0.3, 0, free + 7.5 + 1.6);
  g.add(bridge);
  const windows = new THREE.Mesh(new THREE.BoxGeometry(0.3, 0.86 * B, 1.2), glass);
  windows.position.set(hx1 + 0.05, 0, free + 7.5 + 1.9);
  g.add(windows);
  const mast = new THREE.Mesh(new THREE.CylinderGeometry(0.25, 0.25, 8, 8), white);
  mast.rotation.x = Math.PI / 2;
  mast.position.set(hx1 - (hx1 - hx0) * 0.35, 0, free + 7.5 + 3.2 + 4);
  g.add(mast);
  g.userData = { L, B, D, T, free };
  return g;
}

const SLING_M = 2; // drawn only: the plant has the body right below its attachment point

function buildManifold(m) {
  const L = m.length_m || 10, W = m.width_m || 8, H = m.height_m || 4;
  const g = new THREE.Group();
  g.name = 'manifold';
  const body = new THREE.Mesh(
    new THREE.BoxGeometry(L * 0.92, W * 0.92, H * 0.85),
    new THREE.MeshStandardMaterial({ color: 0x7d8a93, roughness: 0.7, metalness: 0.2 }),
  );
  g.add(body);
  const frame = new THREE.LineSegments(
    new THREE.EdgesGeometry(new THREE.BoxGeometry(L, W, H)),
    new THREE.LineBasicMaterial({ color: CRANE_YELLOW }),
  );
  g.add(frame);
  const postMat = new THREE.MeshStandardMaterial({ color: CRANE_YELLOW, roughness: 0.6 });
  for (const sx of [-1, 1]) {
    for (const sy of [-1, 1]) {
      const post = new THREE.Mesh(new THREE.BoxGeometry(0.6, 0.6, H), postMat);
      post.position.set((sx * L) / 2, (sy * W) / 2, 0);
      g.add(post);
    }
  }
  const pipeMat = new THREE.MeshStandardMaterial({ color: 0xd9822b, roughness: 0.5 });
  for (let i = -1; i <= 1; i++) {
    const pipe = new THREE.Mesh(new THREE.CylinderGeometry(0.45, 0.45, L * 0.95, 12), pipeMat);
    pipe.rotation.z = Math.PI / 2;
    pipe.position.set(0, (i * W) / 4, H / 2 - 0.2);
    g.add(pipe);
  }
  // Slings from the four top corners to the hook, SLING_M above the top.
  const hook = new THREE.Vector3(0, 0, H / 2 + SLING_M);
  const pts = [];
  for (const sx of [-1, 1]) for (const sy of [-1, 1]) pts.push(new THREE.Vector3((sx * L) / 2, (sy * W) / 2, H / 2), hook);
  g.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0x222222 })));
  // The plant's point (scene.manifold, whose depth is manifold_depth) is the rope attachment at
  // the top; the body hangs below it. Origin of the returned group = that point = the hook.
  g.position.set(0, 0, -(H / 2 + SLING_M));
  const outer = new THREE.Group();
  outer.name = 'manifold';
  outer.add(g);
  outer.userData = { L, W, H, hookZ: 0, centreZ: -(H / 2 + SLING_M) };
  return outer;
}

/** Unit-height mesh placed between two points (local +Y along a->b). */
class Segment {
  constructor(geometry, material, parent) {
    this.mesh = new THREE.Mesh(geometry, material);
    parent.add(this.mesh);
  }
  set(a, b) {
    const d = new THREE.Vector3().subVectors(b, a);
    const len = d.length();
    this.mesh.visible = len > 1e-6;
    if (!this.mesh.visible) return;
    this.mesh.position.addVectors(a, b).multiplyScalar(0.5);
    this.mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.divideScalar(len));
    this.mesh.scale.set(1, len, 1);
  }
}

function buildCrane(craneInfo, parent) {
  const mat = new THREE.MeshStandardMaterial({ color: CRANE_YELLOW, roughness: 0.55, metalness: 0.1 });
  const dark = new THREE.MeshStandardMaterial({ color: 0x333333, roughness: 0.7 });
  const r = craneInfo.pedestal_radius_m || 1.5;
  const g = new THREE.Group();
  g.name = 'crane';
  parent.add(g);
  const segs = {
    pedestal: new Segment(new THREE.CylinderGeometry(r * 0.85, r, 1, 24), mat, g),
    housing: new Segment(new THREE.BoxGeometry(r * 1.4, 1, r * 1.4), mat, g),
    lower: new Segment(new THREE.BoxGeometry(1.6, 1, 1.3), mat, g),
    upper: new Segment(new THREE.BoxGeometry(1.2, 1, 1.0), mat, g),
  };
  const joints = [];
  for (let i = 0; i < 3; i++) {
    const j = new THREE.Mesh(new THREE.SphereGeometry(i === 2 ? 0.9 : 1.1, 16, 12), i === 2 ? dark : mat);
    g.add(j);
    joints.push(j);
  }
  const p = [0, 1, 2, 3, 4].map(() => new THREE.Vector3());
  return {
    group: g,
    update(points) {
      for (let i = 0; i < 5; i++) p[i].set(points[i][0], points[i][1], points[i][2]);
      segs.pedestal.set(p[0], p[1]);
      segs.housing.set(p[1], p[2]);
      segs.lower.set(p[2], p[3]);
      segs.upper.set(p[3], p[4]);
      joints[0].position.copy(p[2]);
      joints[1].position.copy(p[3]);
      joints[2].position.copy(p[4]);
    },
  };
}

/** True when WebGL2 is a software rasteriser (probed on a throwaway canvas). */
function isSoftwareGL() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return false;
    const dbg = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch {
    return false;
  }
}

const lerp = (a, b, f) => a + (b - a) * f;
function lerpAngle(a, b, f) {
  let d = b - a;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d < -Math.PI) d += 2 * Math.PI;
  return a + d * f;
}

/** Pose of the scene at plant time t from the buffered state messages (linear interpolation). */
function interpolate(buf, t) {
  if (!buf.length) return null;
  if (t <= buf[0].t) return buf[0].scene;
  const last = buf[buf.length - 1];
  if (t >= last.t) return last.scene;
  let i = buf.length - 2;
  while (i > 0 && buf[i].t > t) i--;
  const A = buf[i], B = buf[i + 1];
  const f = B.t > A.t ? (t - A.t) / (B.t - A.t) : 1;
  const a = A.scene, b = B.scene;
  return {
    vessel: a.vessel.map((v, k) => (k >= 3 ? lerpAngle(v, b.vessel[k], f) : lerp(v, b.vessel[k], f))),
    crane: a.crane.map((pt, k) => pt.map((v, c) => lerp(v, b.crane[k][c], f))),
    manifold: a.manifold.map((v, k) => lerp(v, b.manifold[k], f)),
    refOffset: lerp(a.refOffset, b.refOffset, f),
  };
}

/**
 * A pose the view can draw: vessel [6], crane [5][3], manifold [3], all finite. The gateway
 * writes NaN as null; such a frame is skipped (the picture holds the last good pose) rather
 * than drawn at the origin or interpolated into NaN.
 */
export function validSceneFrame(s) {
  const finite = (a, n) => Array.isArray(a) && a.length >= n && a.slice(0, n).every(Number.isFinite);
  return !!s && finite(s.vessel, 6) && Array.isArray(s.crane) && s.crane.length >= 5 && s.crane.every((p) => finite(p, 3)) && finite(s.manifold, 3);
}

export class PlantView {
  /**
   * @param {HTMLElement} container element the canvas fills
   * @param {object} sceneInfo /api/info scene (not null)
   */
  constructor(container, sceneInfo) {
    this.container = container;
    this.info = sceneInfo;
    this.sea = makeSea(sceneInfo.sea);
    this.buffer = []; // {t, wall, scene}
    this.tDisplay = null;
    this.rate = 1; // plant seconds per wall second, estimated from the pushes
    this.pushInterval = 0.04; // s wall, estimated
    this.lastWall = null;
    this.lastT = null;
    this.framesRendered = 0;
    this.fps = 0;
    this._fpsFrames = 0;
    this._fpsT0 = performance.now();
    this.rovEnabled = true;

    const canvas = document.createElement('canvas');
    canvas.id = 'scene-canvas';
    container.appendChild(canvas);
    this.canvas = canvas;
    // Quality: a software rasteriser (SwiftShader, llvmpipe: headless test browsers) gets no MSAA
    // and a coarser sea; ?aa=0|1, ?seg=N, ?pr=X override (for measurements).
    const q = new URLSearchParams(location.search);
    const soft = isSoftwareGL();
    this.softwareGL = soft;
    const aa = q.has('aa') ? q.get('aa') === '1' : !soft;
    this.seaSegments = Math.max(16, Math.min(512, Number(q.get('seg')) || (soft ? 128 : 220)));
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: aa, preserveDrawingBuffer: true, alpha: false });
    this.basePixelRatio = Number(q.get('pr')) || Math.min(window.devicePixelRatio || 1, 2);
    this.adaptiveResolution = !q.has('pr');
    this._lastAdapt = performance.now();
    renderer.setPixelRatio(this.basePixelRatio);
    renderer.autoClear = false;
    this.renderer = renderer;
    const gl = renderer.getContext();
    const dbg = gl.getExtension('WEBGL_debug_renderer_info');
    this.glRenderer = dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);

    const scene = new THREE.Scene();
    scene.background = SKY.clone();
    this.airFog = new THREE.Fog(SKY.getHex(), 250, 2200);
    this.waterFog = new THREE.FogExp2(DEEP.getHex(), 0.02); // ROV: murky, tens of metres
    this.wideWaterFog = new THREE.FogExp2(DEEP.getHex(), 0.0025); // main camera under water
    scene.fog = this.airFog;
    this.scene = scene;

    const plant = new THREE.Group();
    plant.name = 'plant';
    plant.rotation.x = -Math.PI / 2; // (x, y, z)_plant -> (x, z, -y)_three
    scene.add(plant);
    this.plant = plant;

    scene.add(new THREE.HemisphereLight(0xdfefff, 0x2a3a44, 1.4));
    const sun = new THREE.DirectionalLight(0xfff4e0, 2.2);
    const sunPlant = new THREE.Vector3(-0.4, -0.6, 0.7).normalize();
    sun.position.set(sunPlant.x, sunPlant.z, -sunPlant.y).multiplyScalar(500);
    scene.add(sun);
    this.sunDirThree = sun.position.clone().normalize();

    // Sea: vertex shader over the plant's components (largest first if the GPU has too few uniforms).
    const maxVU = renderer.capabilities.maxVertexUniforms || 256;
    const maxComps = Math.max(1, Math.min(256, maxVU - 48));
    const n = this.sea.comps.length;
    const b0 = n ? this.sea.comps[0].b : 0;
    // A long-crested sea (one heading, the plant's model) with more than a few components uses
    // the profile texture: exact components, cost independent of their number. Otherwise a
    // uniform array, one vec4 per component (largest first if the GPU has too few uniforms).
    this.profileMode = n > 4 && this.sea.comps.every((c) => Math.abs(c.b - b0) < 1e-9) && !q.has('noprofile');
    this.nComps = this.profileMode ? n : Math.min(n, maxComps);
    this.seaDropped = n - this.nComps;
    const maxc = Math.max(1, this.profileMode ? 1 : this.nComps);
    this.waveData = new Float32Array(4 * maxc);
    const seaHalf = 2500;
    const extra = {};
    const defines = {};
    if (this.profileMode) {
      const N = 2048, c = 4, smax = seaHalf * Math.SQRT2 + 10;
      this.profile = { N, c, smax, dir: [Math.cos(b0), Math.sin(b0)], data: new Float32Array(4 * N), center: null };
      this.profile.tex = new THREE.DataTexture(this.profile.data, N, 1, THREE.RGBAFormat, THREE.FloatType);
      this.profile.tex.minFilter = this.profile.tex.magFilter = THREE.NearestFilter;
      this.profile.tex.needsUpdate = true;
      Object.assign(extra, {
        uProfile: { value: this.profile.tex },
        uDir: { value: new THREE.Vector2(...this.profile.dir) },
        uSmax: { value: smax },
        uC: { value: c },
        uSinhC: { value: Math.sinh(c) },
        uN: { value: N },
      });
      defines.PROFILE = 1;
    } else {
      Object.assign(extra, { uWave: { value: this.waveData }, uCount: { value: this.nComps } });
    }
    const seaMat = new THREE.ShaderMaterial({
      vertexShader: seaVertex.replace('__MAXC__', String(maxc)),
      fragmentShader: seaFragment,
      defines,
      uniforms: THREE.UniformsUtils.merge([
        THREE.UniformsLib.fog,
        {
          uOffset: { value: new THREE.Vector2(0, 0) },
          uSunDir: { value: this.sunDirThree },
          uDeep: { value: new THREE.Color(0x0d3b52) },
          uShallow: { value: new THREE.Color(0x2f7f96) },
          uSky: { value: SKY.clone() },
          uOpacity: { value: 0.86 },
        },
      ]),
      fog: true,
      transparent: true,
      side: THREE.DoubleSide,
    });
    // merge() clones values; keep our live arrays/textures.
    for (const [k, v] of Object.entries(extra)) seaMat.uniforms[k] = v;
    this.seaMat = seaMat;
    const seaMesh = new THREE.Mesh(seaGeometry(this.seaSegments, seaHalf), seaMat);
    seaMesh.name = 'sea';
    seaMesh.frustumCulled = false;
    seaMesh.renderOrder = 10;
    plant.add(seaMesh);
    this.seaMesh = seaMesh;

    this.vessel = buildVessel(sceneInfo.hull || {});
    this.vessel.rotation.order = 'ZYX';
    plant.add(this.vessel);
    this.crane = buildCrane(sceneInfo.crane || {}, plant);
    this.manifold = buildManifold(sceneInfo.manifold || {});
    plant.add(this.manifold);

    // Rope tip -> hook: a 1-px line (always visible) plus a thin cylinder for close views.
    this.ropeGeom = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]);
    const rope = new THREE.Line(this.ropeGeom, new THREE.LineBasicMaterial({ color: 0x9aa0a6 }));
    rope.frustumCulled = false;
    plant.add(rope);
    this.ropeTube = new Segment(new THREE.CylinderGeometry(0.12, 0.12, 1, 6), new THREE.MeshBasicMaterial({ color: 0x8a9096 }), plant);

    // Reference (target) depth marker: a green rectangle where the manifold centre should be.
    const m = this.manifold.userData;
    const rx = m.L * 0.75, ry = m.W * 0.75;
    const ring = new THREE.LineLoop(
      new THREE.BufferGeometry().setFromPoints([
        new THREE.Vector3(-rx, -ry, 0), new THREE.Vector3(rx, -ry, 0), new THREE.Vector3(rx, ry, 0), new THREE.Vector3(-rx, ry, 0),
      ]),
      new THREE.LineBasicMaterial({ color: 0x3ddc84 }),
    );
    ring.name = 'reference';
    plant.add(ring);
    this.refRing = ring;

    // ROV lamp.
    this.rovLamp = new THREE.SpotLight(0xe8f4ff, 6000, 120, 0.5, 0.5, 2);
    scene.add(this.rovLamp);
    scene.add(this.rovLamp.target);

    // Cameras.
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.5, 6000);
    this.camera.position.copy(this.toThree([-120, -115, 55]));
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.copy(this.toThree([-12, -8, 4]));
    this.controls.enableDamping = true;
    this.controls.maxDistance = 2500;
    this.controls.update();
    this.rovCamera = new THREE.PerspectiveCamera(60, 4 / 3, 0.3, 400);

    this.resize();
    this._ro = new ResizeObserver(() => this.resize());
    this._ro.observe(container);
  }

  toThree(p) {
    return new THREE.Vector3(p[0], p[2], -p[1]);
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.canvas.style.width = w + 'px';
    this.canvas.style.height = h + 'px';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /** Feeds one state message (t_s, scene, signals). */
  push(msg) {
    if (!validSceneFrame(msg.scene) || !Number.isFinite(msg.t_s)) return;
    const wall = performance.now() / 1000;
    const t = msg.t_s;
    if (this.lastT != null && t < this.lastT - 1e-9) {
      // Plant restarted (new gateway): start over.
      this.buffer = [];
      this.tDisplay = null;
    }
    this.lastT = t;
    this.lastWall = wall;
    const sig = msg.signals || {};
    // Where the reference depth is relative to the manifold centre (depth is positive down).
    const ref = Number.isFinite(sig.reference_depth) ? sig.reference_depth : sig.target_depth;
    const refOffset = Number.isFinite(ref) && Number.isFinite(sig.manifold_depth) ? -(ref - sig.manifold_depth) : 0;
    this.buffer.push({ t, wall, scene: { vessel: msg.scene.vessel, crane: msg.scene.crane, manifold: msg.scene.manifold, refOffset } });
    while (this.buffer.length > 2 && this.buffer[0].wall < wall - 10) this.buffer.shift();
    if (this.buffer.length > 400) this.buffer.shift();
    // Plant rate and push interval over the last ~8 s of wall time: robust to messages that
    // arrive in bursts when the page's main thread was busy.
    let i = this.buffer.length - 1;
    while (i > 0 && wall - this.buffer[i - 1].wall < 8) i--;
    const A = this.buffer[i], n = this.buffer.length - 1 - i;
    if (n >= 3 && wall - A.wall > 0.3) {
      this.rate = Math.min(Math.max((t - A.t) / (wall - A.wall), 0), 1000);
      this.pushInterval = (wall - A.wall) / n;
      let gap = 0;
      for (let j = i + 1; j < this.buffer.length; j++) gap = Math.max(gap, this.buffer[j].wall - this.buffer[j - 1].wall);
      this.maxGap = Math.min(gap, 1.0);
    }
  }

  /** Plant time to draw: one and a half pushes behind the newest, advanced smoothly. */
  advanceClock(dtWall) {
    if (!this.buffer.length) return null;
    const newest = this.buffer[this.buffer.length - 1];
    const nowWall = performance.now() / 1000;
    // Lag behind the newest push: enough to bridge the longest recent gap between pushes (they
    // arrive in bursts when the page or the box is busy); rises at once, decays slowly.
    const want = Math.max(1.5 * this.pushInterval, 1.2 * (this.maxGap || 0)) * this.rate;
    this.delay = want > (this.delay || 0) ? want : this.delay + (want - this.delay) * Math.min(1, dtWall * 0.2);
    const delay = this.delay;
    const target = newest.t + (nowWall - newest.wall) * this.rate - delay;
    if (this.tDisplay == null || Math.abs(target - this.tDisplay) > Math.max(1, 10 * delay)) {
      this.tDisplay = Math.min(target, newest.t);
    } else {
      this.tDisplay += dtWall * this.rate;
      this.tDisplay += (target - this.tDisplay) * Math.min(1, dtWall * 1.0);
    }
    this.tDisplay = Math.min(this.tDisplay, newest.t); // a paused plant freezes the picture
    return this.tDisplay;
  }

  elevation(x, y, t) {
    return elevation(this.sea, x, y, t);
  }

  /** Draws one frame; returns true when a pose was drawn. */
  render(dtWall) {
    const t = this.advanceClock(dtWall);
    const pose = t == null ? null : interpolate(this.buffer, t);
    if (pose) this.applyPose(pose, t);
    this.controls.update();

    const r = this.renderer;
    // Viewport and scissor are in CSS pixels (three.js scales them by the pixel ratio).
    const size = r.getSize(new THREE.Vector2());
    const w = size.x, h = size.y;
    r.setScissorTest(false);
    r.setViewport(0, 0, w, h);
    r.setClearColor(SKY);
    r.clear();
    // Main camera: underwater fog when the camera is below the surface (three y = plant z).
    const below = this.camera.position.y < 0;
    this.scene.fog = below ? this.wideWaterFog : this.airFog;
    this.scene.background = below ? DEEP : SKY;
    this.seaMesh.visible = true;
    r.render(this.scene, this.camera);

    if (this.rovEnabled && pose) {
      const iw = Math.round(Math.min(w * 0.32, h * 0.45 * (4 / 3)));
      const ih = Math.round(iw * 0.75);
      const x0 = w - iw - 8, y0 = 8;
      this.rovRectCss = { x: x0, y: y0, w: iw, h: ih };
      const pr = r.getPixelRatio(); // drawing-buffer pixels, GL origin bottom-left (tests)
      this.rovRect = { x: Math.round(x0 * pr), y: Math.round(y0 * pr), w: Math.round(iw * pr), h: Math.round(ih * pr) };
      r.setScissorTest(true);
      r.setScissor(x0, y0, iw, ih);
      r.setViewport(x0, y0, iw, ih);
      r.setClearColor(DEEP);
      r.clear();
      this.scene.fog = this.waterFog;
      this.scene.background = null;
      this.seaMesh.visible = false;
      this.rovCamera.aspect = iw / ih;
      this.rovCamera.updateProjectionMatrix();
      r.render(this.scene, this.rovCamera);
      this.seaMesh.visible = true;
      this.scene.fog = this.airFog;
      this.scene.background = SKY;
      r.setScissorTest(false);
    } else {
      this.rovRect = this.rovRectCss = null;
    }
    this.framesRendered++;
    this._fpsFrames++;
    const now = performance.now();
    if (now - this._fpsT0 >= 1000) {
      this.fps = (this._fpsFrames * 1000) / (now - this._fpsT0);
      this._fpsFrames = 0;
      this._fpsT0 = now;
      this.adaptResolution(now);
    }
    return !!pose;
  }

  /**
   * Long-crested profile at time t: f(s) = sum C_j cos(k_j s') + S_j sin(k_j s'), s' = s + s0,
   * s0 = centre . dir. cos/sin(k_j s') are tabulated once per grid centre; per frame it is
   * N x n multiply-adds, in double precision.
   */
  fillProfile(t, cx, cy) {
    const P = this.profile, comps = this.sea.comps, n = comps.length, N = P.N;
    if (!P.center || P.center[0] !== cx || P.center[1] !== cy) {
      P.center = [cx, cy];
      const s0 = cx * P.dir[0] + cy * P.dir[1];
      P.cos = new Float64Array(n * N);
      P.sin = new Float64Array(n * N);
      P.k = comps.map((c) => c.k);
      const sh = Math.sinh(P.c);
      for (let i = 0; i < N; i++) {
        const u = -1 + (2 * i) / (N - 1);
        const sw = (P.smax * Math.sinh(P.c * u)) / sh + s0;
        for (let j = 0; j < n; j++) {
          P.cos[j * N + i] = Math.cos(comps[j].k * sw);
          P.sin[j * N + i] = Math.sin(comps[j].k * sw);
        }
      }
      P.f = new Float64Array(N);
      P.fd = new Float64Array(N);
    }
    const r = rampFactor(this.sea.ramp_s, t);
    P.f.fill(0);
    P.fd.fill(0);
    for (let j = 0; j < n; j++) {
      const c = comps[j], ph = c.w * t + c.phi;
      const C = r * c.a * Math.cos(ph), S = r * c.a * Math.sin(ph), k = c.k;
      const cs = P.cos.subarray(j * N, j * N + N), sn = P.sin.subarray(j * N, j * N + N);
      for (let i = 0; i < N; i++) {
        P.f[i] += C * cs[i] + S * sn[i];
        P.fd[i] += k * (S * cs[i] - C * sn[i]);
      }
    }
    for (let i = 0; i < N; i++) {
      P.data[4 * i] = P.f[i];
      P.data[4 * i + 1] = P.fd[i];
    }
    P.tex.needsUpdate = true;
  }

  /** Dynamic resolution: drop the pixel ratio while below 12 fps (to half), raise it above 40. */
  adaptResolution(now) {
    if (!this.adaptiveResolution || now - this._lastAdapt < 2000) return;
    const pr = this.renderer.getPixelRatio();
    let next = pr;
    if (this.fps < 12) next = Math.max(0.5 * this.basePixelRatio, pr * 0.75);
    else if (this.fps > 40) next = Math.min(this.basePixelRatio, pr / 0.75);
    if (Math.abs(next - pr) > 1e-3) {
      this.renderer.setPixelRatio(next);
      this.resize();
      this._lastAdapt = now;
    }
  }

  /** Camera presets: 'ship' (starboard quarter), 'crane' (close to the boom), 'lift' (side
   * view under water from the hull down to the manifold). */
  setView(name) {
    const p = this.lastPose;
    const O = p ? p.vessel : [0, 0, 0];
    const tip = p ? p.crane[4] : [-25, -17, 30];
    const top = p ? p.crane[1] : [-25, -6.5, 13];
    const m = p ? p.manifold : [tip[0], tip[1], -200];
    let cam, tgt;
    if (name === 'crane') {
      cam = [tip[0] - 40, tip[1] - 38, tip[2] + 6];
      tgt = [(top[0] + tip[0]) / 2, (top[1] + tip[1]) / 2, (top[2] + tip[2]) / 2];
    } else if (name === 'lift') {
      const zc = (tip[2] + m[2]) / 2;
      const span = tip[2] - m[2] + 40;
      const d = span / 2 / Math.tan((this.camera.fov * Math.PI) / 360) * 1.1;
      cam = [tip[0] - 0.25 * d, tip[1] - d, zc];
      tgt = [tip[0], tip[1], zc];
    } else {
      cam = [O[0] - 120, O[1] - 115, O[2] + 55];
      tgt = [O[0] - 12, O[1] - 8, O[2] + 4];
    }
    this.camera.position.copy(this.toThree(cam));
    this.controls.target.copy(this.toThree(tgt));
    this.controls.update();
  }

  applyPose(pose, t) {
    this.lastPose = pose;
    const v = pose.vessel;
    this.vessel.position.set(v[0], v[1], v[2]);
    this.vessel.rotation.set(v[3], v[4], v[5], 'ZYX');
    this.crane.update(pose.crane);
    const m = pose.manifold;
    const mu = this.manifold.userData;
    this.manifold.position.set(m[0], m[1], m[2]);
    const hook = new THREE.Vector3(m[0], m[1], m[2] + mu.hookZ);
    const tip = new THREE.Vector3(...pose.crane[4]);
    const pa = this.ropeGeom.attributes.position;
    pa.setXYZ(0, tip.x, tip.y, tip.z);
    pa.setXYZ(1, hook.x, hook.y, hook.z);
    pa.needsUpdate = true;
    this.ropeTube.set(tip, hook);
    const refZ = m[2] + pose.refOffset + mu.centreZ; // box centre at the reference depth
    this.refRing.position.set(m[0], m[1], refZ);

    // Sea at the same plant time, centred on the vessel (grid snapped so it does not swim).
    const snap = 50;
    this.seaMesh.position.set(Math.round(v[0] / snap) * snap, Math.round(v[1] / snap) * snap, 0);
    this.seaMat.uniforms.uOffset.value.set(this.seaMesh.position.x, this.seaMesh.position.y);
    if (this.profileMode) this.fillProfile(t, this.seaMesh.position.x, this.seaMesh.position.y);
    else fillShaderData(this.sea, t, this.waveData, this.nComps);

    // ROV: holds station beside the manifold at the reference depth, looking at it.
    const rovPlant = [m[0] + 0.9 * mu.L + 6, m[1] + 0.9 * mu.W + 6, refZ + 1.5];
    this.rovCamera.position.copy(this.toThree(rovPlant));
    this.rovCamera.lookAt(this.toThree([m[0], m[1], refZ + 1]));
    this.rovLamp.position.copy(this.rovCamera.position);
    this.rovLamp.target.position.copy(this.toThree([m[0], m[1], m[2] + mu.centreZ]));
  }

  /** Reads the drawing buffer (preserveDrawingBuffer) and summarises it for tests. */
  canvasStats() {
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const hex = SKY.getHex(); // sRGB, as the canvas holds it
    const bg = [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255];
    const colors = new Set();
    let n = 0, nonBg = 0;
    const step = Math.max(1, Math.floor(Math.sqrt((w * h) / 40000)));
    for (let y = 0; y < h; y += step) {
      for (let x = 0; x < w; x += step) {
        const i = 4 * (y * w + x);
        const r = px[i], g = px[i + 1], b = px[i + 2];
        colors.add((r << 16) | (g << 8) | b);
        n++;
        if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 24) nonBg++;
      }
    }
    return { width: w, height: h, sampled: n, distinctColors: colors.size, nonBackgroundFraction: n ? nonBg / n : 0, background: bg };
  }
}
