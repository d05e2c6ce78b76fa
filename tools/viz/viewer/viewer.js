// The replay page's code (tools/viz/replay_html.py inlines it with three.js and
// the run's data). World frame z up, metres. The arm is drawn from the DH table
// and the link shapes of common/kin carried in the data; window.viewer is the
// interface tests/viz/test_viewer.py reads the scene through.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/OrbitControls.js';

const D = JSON.parse(document.getElementById('replay-data').textContent);
const M = D.model;
const params = new URLSearchParams(location.search + '&' + location.hash.replace(/^#/, ''));

function rowMajor(a) { const m = new THREE.Matrix4(); m.set(...a); return m; }
function toRowMajor(m) { const e = m.elements; const o = []; for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) o.push(e[c * 4 + r]); return o; }

// ---- kinematics: standard DH, T_{i-1,i} = Rz(q) Tz(d) Tx(a) Rx(alpha) (common/kin/ur5e_kin.h)
function dhFrames(q, out) {
  out[0].identity();
  for (let i = 0; i < 6; i++) {
    const ct = Math.cos(q[i]), st = Math.sin(q[i]);
    const ca = Math.cos(M.dh.alpha[i]), sa = Math.sin(M.dh.alpha[i]), a = M.dh.a[i], d = M.dh.d[i];
    out[i + 1].set(ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1);
    out[i + 1].premultiply(out[i]);
  }
  return out;
}

// ---- scene ------------------------------------------------------------------
const view = document.getElementById('view');
const T0 = performance.now();
// Software GL (SwiftShader) pays for every sample: multisampling only on a
// GPU, or with ?aa=1. The first WebGL context starts Chromium's GPU process
// (most of the opening time in software): the probe is the renderer itself.
function isSoftware(r) {
  const gl = r.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  return /swiftshader|llvmpipe|software/i.test(info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '');
}
let renderer = new THREE.WebGLRenderer({ antialias: params.get('aa') === '1' });
const software = isSoftware(renderer);
if (!software && params.get('aa') !== '0' && params.get('aa') !== '1') {
  renderer.dispose();
  renderer.forceContextLoss();
  renderer = new THREE.WebGLRenderer({ antialias: true });
}
// Colours as written, no per-pixel sRGB conversion (a pow per channel per
// pixel, a quarter of a software frame).
THREE.ColorManagement.enabled = false;
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
// While the scene moves, software GL renders fewer pixels (the canvas is
// scaled up); 0.25 s after the last change one frame at full resolution.
const fullRatio = window.devicePixelRatio || 1;
const motionRatio = fullRatio * (params.has('motionres') ? Number(params.get('motionres')) : (software ? 0.5 : 1));
renderer.setPixelRatio(fullRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef1f4);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1.5, -2.0, 3.0);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
camera.up.set(0, 0, 1);
let renderQueued = false, lastChange = -1e9, sharpTimer = null;
function draw() {
  const ms = performance.now();
  const moving = ms - lastChange < 250;
  lastChange = ms;
  const ratio = moving ? motionRatio : fullRatio;
  if (renderer.getPixelRatio() !== ratio) renderer.setPixelRatio(ratio);
  renderer.render(scene, camera);
  if (ratio !== fullRatio) {
    clearTimeout(sharpTimer);
    sharpTimer = setTimeout(() => { renderer.setPixelRatio(fullRatio); renderer.render(scene, camera); }, 260);
  }
}
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => { renderQueued = false; draw(); });
}
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', () => requestRender());

const base = rowMajor(D.scene.base);
// Lambert: the cheapest lit material, and one shader program for nearly everything.
const mat = (c, extra) => new THREE.MeshLambertMaterial(Object.assign({ color: c }, extra || {}));

function boxMesh(size, material) { return new THREE.Mesh(new THREE.BoxGeometry(size[0], size[1], size[2]), material); }
function fixed(obj, m) { obj.matrixAutoUpdate = false; obj.matrix.copy(m); return obj; }

{ // table and obstacles
  const t = D.scene.table;
  const top = boxMesh(t.size, mat(0xd9c9a3));
  top.position.set(...t.c);
  scene.add(top);
  const grid = new THREE.GridHelper(Math.max(t.size[0], t.size[1]), Math.round(Math.max(t.size[0], t.size[1]) / 0.1), 0xb8a77f, 0xc9b993);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(t.c[0], t.c[1], t.c[2] + t.size[2] / 2 + 0.0005);
  scene.add(grid);
  for (const o of D.scene.obstacles) scene.add(fixed(boxMesh(o.size, mat(0x8a8f99, { transparent: true, opacity: 0.75 })), rowMajor(o.T)));
}

// ---- the arm: one group per DH frame, the shapes of ur5e_geom.h in them, the hand at the TCP
function buildArm(ghost) {
  const colours = { tube: 0xc9ced6, joint: 0x3f77b0, base: 0x59606b, hand: 0x2b2f36, finger: 0x4a5059, pad: 0xf2a23a };
  const m = {};
  for (const k in colours) {
    // the ghost is pushed back in depth: where it coincides with the measured
    // arm it is hidden, so only a difference shows (orange)
    m[k] = ghost ? new THREE.MeshBasicMaterial({ color: 0xff8c1a, transparent: true, opacity: 0.3, depthWrite: false,
                                                 polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 8 })
                 : mat(colours[k]);
  }
  const root = fixed(new THREE.Group(), base);
  const links = [];
  for (let i = 0; i < 7; i++) { const g = new THREE.Group(); g.matrixAutoUpdate = false; links.push(g); root.add(g); }
  for (const s of M.shapes) {
    const which = s.link === 0 ? 'base' : (/arm/.test(s.name) ? 'tube' : 'joint');
    const geo = s.kind === 'capsule' ? new THREE.CapsuleGeometry(s.radius, s.length, 4, 16).rotateX(Math.PI / 2)
                                     : new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
    const mesh = fixed(new THREE.Mesh(geo, m[which]), rowMajor(s.T));
    mesh.name = s.name;
    links[s.link].add(mesh);
  }
  const hand = fixed(new THREE.Group(), rowMajor(M.tcp_in_flange));
  links[6].add(hand);
  const boxes = M.hand_open.map((b, i) => {
    const kind = b.name === 'palm' ? 'hand' : (b.name.startsWith('pad') ? 'pad' : 'finger');
    const mesh = boxMesh(b.size, m[kind]);
    mesh.name = b.name;
    const holder = new THREE.Group();   // a pad turns about TCP y through its centre
    holder.add(mesh);
    hand.add(holder);
    return { holder, open: M.hand_open[i].c, closed: M.hand_closed[i].c, pad: kind === 'pad' };
  });
  scene.add(root);
  return { root, links, hand, boxes, frames: Array.from({ length: 7 }, () => new THREE.Matrix4()) };
}

function setArm(arm, s) {  // s: [q1..q6, width, rotation]
  dhFrames(s, arm.frames);
  for (let i = 0; i < 7; i++) { arm.links[i].matrix.copy(arm.frames[i]); arm.links[i].matrixWorldNeedsUpdate = true; }
  const f = Math.min(1, Math.max(0, s[6] / M.width_max));
  for (const b of arm.boxes) {
    b.holder.position.set(...[0, 1, 2].map(k => b.closed[k] + f * (b.open[k] - b.closed[k])));
    if (b.pad) b.holder.rotation.set(0, s[7], 0);
  }
}

const arm = buildArm(false);
const ghost = D.q_cmd ? buildArm(true) : null;

// ---- pieces: cells of common/soma, the piece frame at cell (0,0,0)'s centre
const pieces = {};
const cellGeo = new THREE.BoxGeometry(D.scene.cube * 0.985, D.scene.cube * 0.985, D.scene.cube * 0.985);
const cellEdges = new THREE.EdgesGeometry(cellGeo);
// One geometry per piece (cells and their edges merged): the draw calls are
// what software GL pays for most.
function merged(geos) {
  const pos = [], nrm = [], idx = [];
  let base = 0;
  for (const g of geos) {
    pos.push(...g.attributes.position.array);
    if (g.attributes.normal) nrm.push(...g.attributes.normal.array);
    if (g.index) for (const i of g.index.array) idx.push(i + base);
    base += g.attributes.position.count;
  }
  const out = new THREE.BufferGeometry();
  out.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  if (nrm.length) out.setAttribute('normal', new THREE.Float32BufferAttribute(nrm, 3));
  if (idx.length) out.setIndex(idx);
  return out;
}
function pieceGroup(p, solid) {
  const g = new THREE.Group();
  const colour = new THREE.Color(p.colour);
  const at = c => c.map(x => x * D.scene.cube);
  if (solid) g.add(new THREE.Mesh(merged(p.cells.map(c => cellGeo.clone().translate(...at(c)))), mat(colour)));
  const lm = new THREE.LineBasicMaterial(solid ? { color: 0x202020, transparent: true, opacity: 0.5 } : { color: colour, transparent: true, opacity: 0.7 });
  g.add(new THREE.LineSegments(merged(p.cells.map(c => cellEdges.clone().translate(...at(c)))), lm));
  scene.add(g);
  return g;
}
const goals = new THREE.Group();
for (const name of D.scene.order) {
  const p = D.scene.pieces[name];
  const g = pieceGroup(p, true);
  g.name = 'piece:' + name;
  const goal = pieceGroup(p, false);
  goal.matrixAutoUpdate = false; goal.matrix.copy(rowMajor(p.goal));
  scene.remove(goal); goals.add(goal);
  pieces[name] = { g, track: D.pieces[name] || null, start: rowMajor(p.start) };
}
scene.add(goals);

// ---- the plan's TCP path and the report's contact markers
const pathLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(D.tcp_path.map(p => new THREE.Vector3(...p))),
                                new THREE.LineBasicMaterial({ color: 0xc2185b }));
scene.add(pathLine);
const markers = [];
const episodes = (D.report && D.report.episodes) || [];
for (const e of episodes) {
  if (!e.place) { markers.push(null); continue; }
  const g = new THREE.Group();
  const ball = new THREE.Mesh(new THREE.SphereGeometry(0.018, 20, 12), new THREE.MeshBasicMaterial({ color: 0xff1744, transparent: true, opacity: 0.9, depthTest: false }));
  const ring = new THREE.Mesh(new THREE.TorusGeometry(0.04, 0.004, 8, 32), new THREE.MeshBasicMaterial({ color: 0xff1744, depthTest: false }));
  ball.renderOrder = ring.renderOrder = 10;
  g.add(ball, ring);
  g.position.set(...e.place);
  scene.add(g);
  markers.push({ g, ball, ring, e });
}

// ---- state at time t ------------------------------------------------------------
const N = D.q.length;
function sampleAt(arr, t) {
  const x = Math.min(N - 1, Math.max(0, t * D.rate));
  const i = Math.min(N - 2, Math.floor(x)), f = N > 1 ? x - i : 0;
  if (N === 1) return arr[0].slice();
  return arr[i].map((v, k) => v + f * (arr[i + 1][k] - v));
}
const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
function poseAt(track, t, m) {
  let lo = 0, hi = track.length - 1;
  if (t <= track[0][0]) hi = 0; else if (t >= track[hi][0]) lo = hi;
  else while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (track[mid][0] <= t) lo = mid; else hi = mid; }
  const a = track[lo], b = track[hi];
  const f = hi === lo ? 0 : (t - a[0]) / (b[0] - a[0]);
  qa.set(a[5], a[6], a[7], a[4]); qb.set(b[5], b[6], b[7], b[4]);
  qa.slerp(qb, f);
  m.compose(new THREE.Vector3(a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), a[3] + f * (b[3] - a[3])), qa, new THREE.Vector3(1, 1, 1));
  return m;
}

let now = 0;
function apply(t, noRender) {
  now = Math.min(D.duration, Math.max(0, t));
  setArm(arm, sampleAt(D.q, now));
  if (ghost) {
    // Where the commanded arm coincides with the measured one it is hidden
    // behind it anyway: not drawn then (it costs a third of a software frame).
    const c = sampleAt(D.q_cmd, now), m = sampleAt(D.q, now);
    let apart = Math.abs(c[6] - m[6]) > 0.002 || Math.abs(c[7] - m[7]) > 0.01;
    for (let k = 0; k < 6 && !apart; k++) apart = Math.abs(c[k] - m[k]) > 0.002;
    ghost.apart = apart;
    ghost.root.visible = apart && showGhost;
    if (apart) setArm(ghost, c);
  }
  for (const name in pieces) {
    const p = pieces[name];
    p.g.matrixAutoUpdate = false;
    if (p.track && p.track.length) poseAt(p.track, now, p.g.matrix); else p.g.matrix.copy(p.start);
    p.g.matrixWorldNeedsUpdate = true;
  }
  for (const mk of markers) {
    if (!mk) continue;
    const hot = now >= mk.e.t0 - 0.3 && now <= mk.e.t1 + 1.0;
    mk.hot = hot;
    mk.g.visible = showMarkers.checked;
    mk.ball.material.opacity = hot ? 0.95 : 0.3;
    mk.ring.visible = hot;
    mk.g.scale.setScalar(hot ? 1.6 : 1.0);
  }
  ui.update();
  if (!noRender) requestRender();
}

// ---- camera -----------------------------------------------------------------------
function defaultCamera() {
  // around the base, the arm at its first pose and every piece's start and goal
  const pts = [new THREE.Vector3().setFromMatrixPosition(base)];
  for (const F of dhFrames(D.q[0], Array.from({ length: 7 }, () => new THREE.Matrix4()))) pts.push(new THREE.Vector3().setFromMatrixPosition(F.premultiply(base)));
  for (const name of D.scene.order) for (const k of ['start', 'goal']) pts.push(new THREE.Vector3(D.scene.pieces[name][k][3], D.scene.pieces[name][k][7], D.scene.pieces[name][k][11]));
  const box = new THREE.Box3().setFromPoints(pts);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const c = sphere.center, dist = 1.05 * sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
  const dir = new THREE.Vector3(0.55, -0.7, 0.45).normalize().multiplyScalar(dist);
  return [c.x + dir.x, c.y + dir.y, c.z + dir.z, c.x, c.y, c.z];
}
function setCamera(v) { camera.position.set(v[0], v[1], v[2]); controls.target.set(v[3], v[4], v[5]); controls.update(); }
const camParam = (params.get('cam') || '').split(',').map(Number);
setCamera(camParam.length === 6 && camParam.every(Number.isFinite) ? camParam : defaultCamera());

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  requestRender();
}
window.addEventListener('resize', resize);


// ---- the page around the scene -------------------------------------------------------
const $ = id => document.getElementById(id);
const fmt = (x, n) => (x === undefined || x === null) ? '-' : Number(x).toFixed(n);
const esc = s => String(s).replace(/[&<>"]/g, c => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
const kindColour = { pick: '#2e7d32', place: '#1565c0', 're-grasp': '#ef6c00', grip: '#9aa3ad' };
function toggle(label, colour, on, fn) {
  const l = document.createElement('label');
  l.innerHTML = `<input type="checkbox"${on ? ' checked' : ''}> <span class="sw" style="background:${colour}"></span>${esc(label)}`;
  const box = l.querySelector('input');
  box.addEventListener('change', () => { fn(box.checked); apply(now); });
  $('legend').appendChild(l);
  return box;
}
$('title').textContent = D.title;
$('mode').textContent = D.mode === 'log' ? `run log (${D.joint_channel}), ${fmt(D.duration, 1)} s` : `plan only (kinematic timing), ${fmt(D.duration, 1)} s`;
toggle(D.mode === 'log' ? 'measured arm' : 'planned arm', '#3f77b0', true, v => { arm.root.visible = v; });
let showGhost = true;
if (ghost) toggle('planned (commanded) arm', '#ff8c1a', true, v => { showGhost = v; });
toggle('planned TCP path', '#c2185b', true, v => { pathLine.visible = v; });
toggle('goals', '#888', true, v => { goals.visible = v; });
const showMarkers = toggle('contacts', '#ff1744', true, () => {});

const R = D.report;
if (R) {
  $('status').textContent = R.ok ? 'OK' : 'FAILED';
  $('status').className = R.ok ? 'ok' : 'fail';
  $('why').innerHTML = R.why.map(w => `<li>${esc(w)}</li>`).join('');
  $('errors').innerHTML = R.pieces.length ? '<table><tr><th>piece</th><th>mm</th><th>deg</th><th>cells mm</th><th>rest</th><th></th></tr>' +
    R.pieces.map(p => `<tr class="${p.ok ? '' : 'bad'}"><td><span class="sw" style="background:${D.scene.pieces[p.piece] ? D.scene.pieces[p.piece].colour : '#000'}"></span>${esc(p.piece)}</td>` +
      `<td>${fmt(p.pos_mm, 3)}</td><td>${fmt(p.deg, 3)}</td><td>${fmt(p.cells_mm, 3)}</td><td>${p.at_rest ? 'yes' : 'no'}${p.held ? ', held' : ''}</td><td>${p.ok ? '&#10003;' : '&#10007;'}</td></tr>`).join('') + '</table>' : 'no pieces in the report';
  $('contacts').innerHTML = episodes.length ? '' : 'none';
  episodes.forEach(e => {
    const d = document.createElement('div');
    d.textContent = `${fmt(e.t0, 2)} s ${e.kind}: ${e.text}`;
    d.addEventListener('click', () => ui.seek(e.t0));
    $('contacts').appendChild(d);
  });
}
for (const ev of D.events) {
  if (ev.kind === 'grip') continue;
  const d = document.createElement('div');
  d.innerHTML = `<span class="sw" style="background:${kindColour[ev.kind]}"></span>${fmt(ev.t, 2)} s ${esc(ev.label)} <small>(plan line ${ev.line})</small>`;
  d.addEventListener('click', () => ui.seek(ev.t));
  $('events').appendChild(d);
}

const ui = (() => {
  const slider = $('slider'), marks = $('marks');
  slider.max = D.duration;
  let playing = false, last = 0;
  const mark = (t, cls, colour, title) => {
    const s = document.createElement('span');
    s.style.left = `${100 * t / Math.max(D.duration, 1e-9)}%`;
    if (colour) s.style.background = colour;
    if (cls) s.className = cls;
    s.title = title;
    s.addEventListener('click', () => seek(t));
    marks.appendChild(s);
  };
  for (const ev of D.events) mark(ev.t, 'event ' + ev.kind, kindColour[ev.kind], `${fmt(ev.t, 2)} s: ${ev.label}`);
  for (const e of episodes) mark(e.t0, 'contact', null, `${fmt(e.t0, 2)} s: unplanned ${e.kind}: ${e.text}`);
  function seek(t) { apply(t); writeHash(); }
  function writeHash() {
    const h = new URLSearchParams(location.hash.replace(/^#/, ''));
    h.set('t', now.toFixed(3));
    history.replaceState(null, '', '#' + h.toString().replace(/%2C/g, ','));
  }
  function frame(ts) {
    if (!playing) return;
    const dt = Math.min(0.1, (ts - last) / 1000); last = ts;
    apply(now + dt * Number($('speed').value));
    if (now >= D.duration) { setPlaying(false); writeHash(); return; }
    requestAnimationFrame(frame);
  }
  function setPlaying(p) {
    playing = p;
    $('play').innerHTML = p ? '||' : '&#9654;';
    if (p) { if (now >= D.duration) apply(0); last = performance.now(); requestAnimationFrame(frame); } else writeHash();
  }
  function step(dir) {
    const s = D.stops.concat([0, D.duration]).sort((a, b) => a - b);
    const t = dir > 0 ? s.find(x => x > now + 1e-6) : s.slice().reverse().find(x => x < now - 1e-6);
    seek(t === undefined ? (dir > 0 ? D.duration : 0) : t);
  }
  $('play').addEventListener('click', () => setPlaying(!playing));
  $('prev').addEventListener('click', () => step(-1));
  $('next').addEventListener('click', () => step(1));
  slider.addEventListener('input', () => apply(Number(slider.value)));
  slider.addEventListener('change', writeHash);
  window.addEventListener('keydown', e => {
    if (e.key === ' ') { setPlaying(!playing); e.preventDefault(); }
    else if (e.key === 'ArrowRight') step(1); else if (e.key === 'ArrowLeft') step(-1);
  });
  // The page around the canvas is repainted at most 10 times a second (and
  // once more when the time stops changing): in software each repaint of the
  // bar costs as much as a frame of the scene.
  let lastUi = -1e9, trailing = null;
  function update() {
    const ms = performance.now();
    if (ms - lastUi < 100) {
      if (!trailing) trailing = setTimeout(() => { trailing = null; lastUi = -1e9; update(); }, 110);
      return;
    }
    lastUi = ms;
    slider.value = now;
    $('time').textContent = `${fmt(now, 2)} / ${fmt(D.duration, 2)} s`;
    const past = D.events.filter(e => e.t <= now + 1e-6 && e.kind !== 'grip');
    const hot = markers.filter(m => m && m.hot).map(m => `unplanned ${m.e.kind}: ${m.e.text}`);
    $('now').textContent = [past.length ? 'last: ' + past[past.length - 1].label : 'start'].concat(hot).join('  |  ');
  }
  return { seek, update, setPlaying, isPlaying: () => playing };
})();

function timeFromHash() {
  const h = new URLSearchParams(location.hash.replace(/^#/, '')).get('t');
  if (h === null) return 0;
  if (h === 'end') return D.duration;
  const t = Number(h);
  return Number.isFinite(t) ? t : 0;
}
window.addEventListener('hashchange', () => {
  const t = timeFromHash();
  if (Math.abs(t - now) > 1e-4) apply(t);
});

// ---- what tests read ---------------------------------------------------------------------
function worldPos(o) { o.updateMatrixWorld(true); return new THREE.Vector3().setFromMatrixPosition(o.matrixWorld).toArray(); }
window.viewer = {
  ready: false, readyMs: null, data: D, three: THREE.REVISION, scene, camera, get renderer() { return renderer; },
  seek: t => apply(t), time: () => now, duration: D.duration,
  state() {
    scene.updateMatrixWorld(true);
    const out = { t: now, q: sampleAt(D.q, now), tcp: toRowMajor(arm.hand.matrixWorld), pieces: {}, markers: [] };
    if (ghost) { out.qCmd = sampleAt(D.q_cmd, now); out.tcpGhost = toRowMajor(ghost.hand.matrixWorld); out.ghostShown = ghost.root.visible; }
    for (const name in pieces) out.pieces[name] = toRowMajor(pieces[name].g.matrixWorld);
    for (const mk of markers) out.markers.push(mk ? { visible: mk.g.visible, hot: mk.hot, p: worldPos(mk.g), t0: mk.e.t0 } : null);
    return out;
  },
  // the TCP pose (world, row-major) that the page's FK draws for s = [q1..q6]
  tcpOf(q) {
    const keep = sampleAt(D.q, now);
    setArm(arm, q.concat([0, 0]));
    arm.root.updateMatrixWorld(true);
    const T = toRowMajor(arm.hand.matrixWorld);
    setArm(arm, keep);
    return T;
  },
  project(p) {
    const v = new THREE.Vector3(...p).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height];
  },
  rendered() { return new Promise(res => requestAnimationFrame(() => requestAnimationFrame(res))); },
  // scrub through the whole run, one step per animation frame; frame rate from rAF timestamps
  scrub(frames) {
    return new Promise(res => {
      const stamps = [];
      let i = 0;
      function tick(ts) {
        stamps.push(ts);
        if (i > frames) {
          const dts = stamps.slice(1).map((x, k) => x - stamps[k]);
          res({ frames, ms: stamps[stamps.length - 1] - stamps[0], fps: 1000 * (stamps.length - 1) / (stamps[stamps.length - 1] - stamps[0]),
                worst_ms: Math.max(...dts) });
          return;
        }
        apply(D.duration * i / frames, true);
        draw();
        i++;
        requestAnimationFrame(tick);
      }
      requestAnimationFrame(tick);
    });
  },
};

const T_BUILT = performance.now();
resize();
apply(timeFromHash(), true);
requestAnimationFrame(() => {
  const t1 = performance.now();
  renderer.render(scene, camera);
  renderer.getContext().finish();
  window.viewer.ready = true;
  window.viewer.readyMs = performance.now();
  window.viewer.timing = { scriptStartMs: T0, builtMs: T_BUILT - T0, firstFrameMs: performance.now() - t1, software, antialias: renderer.getContextAttributes().antialias };
  document.title = D.title;
});
