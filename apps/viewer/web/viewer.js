// cheetah-viewer's page: the robot, its RPC plan and telemetry from the server's WebSocket (/ws).
// World frame z up (the robot's), so the camera's up is +z.  window.viewerState says what the page has
// received and built (the tests read it).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const LEG_COLORS = [0xef5350, 0x42a5f5, 0xffa726, 0x66bb6a];   // FR FL BR BL
const PLOT_WINDOW_S = 10;

const state = window.viewerState = {
  connected: false, connects: 0, info: null, frames: 0, received: {}, planReceived: false,
  stateReceived: false, truthReceived: false, robotBuilt: false, footstepMarkers: 0, comPathPoints: 0,
  terrainBuilt: false, legsDrawn: false, replay: null, status: null, errors: [], renders: 0,
  truthSpeed: null, truthTime: null, controllerMode: null, controllerGait: null, lastCommand: null,
};

// --- scene -----------------------------------------------------------------------------------------------
const container = document.getElementById('scene');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x2a3038);
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.02, 200);
camera.up.set(0, 0, 1);
camera.position.set(-0.9, -1.3, 1.0);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.25);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(2, -3, 5);
scene.add(sun);
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

const terrainGroup = new THREE.Group();
scene.add(terrainGroup);

function buildTerrain(t) {
  terrainGroup.clear();
  const groundMat = new THREE.MeshStandardMaterial({ color: 0x59636e, roughness: 0.95 });
  const size = 40;
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(size, size), groundMat);
  if (t.type === 'slope') ground.rotation.y = -t.slope_deg * Math.PI / 180;   // rises along +x
  terrainGroup.add(ground);
  const grid = new THREE.GridHelper(size, size * 2, 0x8a949e, 0x6a747e);
  grid.rotation.x = Math.PI / 2;                                           // grid in the x-y plane
  const gridHolder = new THREE.Group();
  gridHolder.add(grid);
  gridHolder.position.z = 0.001;
  if (t.type === 'slope') gridHolder.rotation.y = -t.slope_deg * Math.PI / 180;
  terrainGroup.add(gridHolder);
  const boxMat = new THREE.MeshStandardMaterial({ color: 0x8d6e63, roughness: 0.8 });
  const platMat = new THREE.MeshStandardMaterial({ color: 0x7e57c2, roughness: 0.8, transparent: true, opacity: 0.8 });
  for (const b of t.boxes) {
    const m = new THREE.Mesh(new THREE.BoxGeometry(...b.size_m), b.platform ? platMat : boxMat);
    m.position.set(...b.center_W);
    m.rotation.z = b.yaw_rad;
    terrainGroup.add(m);
  }
  if (t.rough) {                       // the simulator's height field: heights[j n + i] at (-h + i c, h - j c)
    const { n, cell_m, half_m, heights } = t.rough;
    const g = new THREE.PlaneGeometry(2 * half_m, 2 * half_m, n - 1, n - 1);
    const pos = g.attributes.position;
    for (let k = 0; k < pos.count; k++) {
      const i = Math.round((pos.getX(k) + half_m) / cell_m), j = Math.round((half_m - pos.getY(k)) / cell_m);
      pos.setZ(k, heights[j * n + i] + 0.0005);
    }
    g.computeVertexNormals();
    terrainGroup.add(new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: 0x7a6a55, roughness: 1, flatShading: true })));
  }
  state.terrainBuilt = true;
}

// --- robot -----------------------------------------------------------------------------------------------
const robot = { group: new THREE.Group(), trunk: null, links: [], feet: [], joints: [], built: false, desc: null };
scene.add(robot.group);
const estimateGhost = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1),
  new THREE.MeshBasicMaterial({ color: 0x4fc3f7, wireframe: true }));
estimateGhost.visible = false;
scene.add(estimateGhost);
const UP = new THREE.Vector3(0, 1, 0);

function buildRobot(desc) {
  robot.group.clear();
  robot.desc = desc;
  robot.trunk = new THREE.Mesh(new THREE.BoxGeometry(...desc.trunk_size),
    new THREE.MeshStandardMaterial({ color: 0xb0bec5, metalness: 0.2, roughness: 0.5 }));
  robot.group.add(robot.trunk);
  const nose = new THREE.Mesh(new THREE.BoxGeometry(0.02, desc.trunk_size[1] * 0.6, desc.trunk_size[2] * 0.4),
    new THREE.MeshStandardMaterial({ color: 0x263238 }));
  nose.position.x = desc.trunk_size[0] / 2;
  robot.trunk.add(nose);
  robot.links = []; robot.feet = []; robot.joints = [];
  const radii = [desc.thigh_radius * 0.7, desc.thigh_radius, desc.shank_radius];
  for (let leg = 0; leg < 4; leg++) {
    const mat = new THREE.MeshStandardMaterial({ color: LEG_COLORS[leg], roughness: 0.6 });
    const links = [];
    for (let s = 0; s < 3; s++) {
      const m = new THREE.Mesh(new THREE.CylinderGeometry(radii[s], radii[s], 1, 12), mat);
      robot.group.add(m);
      links.push(m);
    }
    robot.links.push(links);
    const foot = new THREE.Mesh(new THREE.SphereGeometry(desc.foot_radius, 16, 12),
      new THREE.MeshStandardMaterial({ color: 0x555555 }));
    robot.group.add(foot);
    robot.feet.push(foot);
  }
  estimateGhost.scale.set(...desc.trunk_size);
  robot.group.visible = false;
  robot.built = true;
  state.robotBuilt = true;
}

function placeSegment(mesh, a, b) {
  const d = new THREE.Vector3().subVectors(b, a);
  const len = d.length();
  mesh.visible = len > 1e-6;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.scale.set(1, len, 1);
  mesh.quaternion.setFromUnitVectors(UP, d.divideScalar(len));
}

const truth = { p: new THREE.Vector3(), q: new THREE.Quaternion(), feet: [], contact: [0, 0, 0, 0], f: [] };

function onTruth(m, legsB) {
  truth.p.set(...m.p_W);
  truth.q.set(m.quat_WB[1], m.quat_WB[2], m.quat_WB[3], m.quat_WB[0]);
  truth.contact = m.contact;
  truth.feet = [0, 1, 2, 3].map(l => new THREE.Vector3(m.p_foot_W[3 * l], m.p_foot_W[3 * l + 1], m.p_foot_W[3 * l + 2]));
  truth.f = [0, 1, 2, 3].map(l => new THREE.Vector3(m.f_foot_W[3 * l], m.f_foot_W[3 * l + 1], m.f_foot_W[3 * l + 2]));
  if (!robot.built || m.p_W[0] === null) return;
  robot.group.visible = true;
  robot.trunk.position.copy(truth.p);
  robot.trunk.quaternion.copy(truth.q);
  if (legsB) {
    for (let leg = 0; leg < 4; leg++) {
      const pts = legsB[leg].map(p => new THREE.Vector3(...p).applyQuaternion(truth.q).add(truth.p));
      for (let s = 0; s < 3; s++) placeSegment(robot.links[leg][s], pts[s], pts[s + 1]);
      robot.feet[leg].position.copy(pts[3]);
    }
    state.legsDrawn = true;
  }
  for (let leg = 0; leg < 4; leg++)
    robot.feet[leg].material.color.setHex(m.contact[leg] ? 0x76ff03 : 0x555555);
  updateArrows();
}

function onEstimate(m) {
  if (!robot.desc || m.p_W[0] === null) return;
  estimateGhost.visible = true;
  estimateGhost.position.set(...m.p_W);
  estimateGhost.quaternion.set(m.quat_WB[1], m.quat_WB[2], m.quat_WB[3], m.quat_WB[0]);
  if (!state.truthReceived) {          // no simulator: the trunk from the estimate, legs not drawn
    robot.group.visible = true;
    robot.trunk.position.copy(estimateGhost.position);
    robot.trunk.quaternion.copy(estimateGhost.quaternion);
    for (const links of robot.links) for (const l of links) l.visible = false;
    for (let leg = 0; leg < 4; leg++)
      robot.feet[leg].position.set(m.p_foot_W[3 * leg], m.p_foot_W[3 * leg + 1], m.p_foot_W[3 * leg + 2]);
  }
}

// --- plan: predicted CoM path, footsteps of every segment, forces --------------------------------------
const MAX_SEGMENTS = 64;
const comPath = new THREE.Line(new THREE.BufferGeometry().setAttribute('position',
  new THREE.BufferAttribute(new Float32Array(3 * (MAX_SEGMENTS + 1)), 3)),
  new THREE.LineBasicMaterial({ color: 0xffeb3b, depthTest: false }));
comPath.frustumCulled = false;
comPath.renderOrder = 10;              // drawn over the trunk it runs through
scene.add(comPath);
const comKnots = new THREE.InstancedMesh(new THREE.SphereGeometry(0.01, 8, 6),
  new THREE.MeshBasicMaterial({ color: 0xffeb3b, depthTest: false }), MAX_SEGMENTS + 1);
comKnots.renderOrder = 10;
comKnots.count = 0;
comKnots.frustumCulled = false;
scene.add(comKnots);
const footsteps = new THREE.InstancedMesh(new THREE.CylinderGeometry(0.024, 0.024, 0.006, 16),
  new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.85 }), 4 * MAX_SEGMENTS);
footsteps.count = 0;
footsteps.frustumCulled = false;
scene.add(footsteps);
const planArrows = [], truthArrows = [];
for (let leg = 0; leg < 4; leg++) {
  const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, LEG_COLORS[leg], 0.04, 0.025);
  a.visible = false; scene.add(a); planArrows.push(a);
  const b = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xdddddd, 0.03, 0.015);
  b.visible = false; scene.add(b); truthArrows.push(b);
}
let lastPlan = null;

function forceScale() {       // half the weight on one foot draws 0.25 m long
  const mass = robot.desc ? robot.desc.mass : 9;
  return 0.25 / (0.5 * mass * 9.81);
}

function setArrow(arrow, origin, f, on) {
  const len = f.length() * forceScale();
  arrow.visible = on && len > 0.005;
  if (!arrow.visible) return;
  arrow.position.copy(origin);
  arrow.setDirection(f.clone().normalize());
  arrow.setLength(len, Math.min(0.04, 0.3 * len), Math.min(0.025, 0.2 * len));
}

function updateArrows() {
  for (let leg = 0; leg < 4; leg++) {
    const foot = truth.feet[leg];
    if (!foot) continue;
    setArrow(truthArrows[leg], foot, truth.f[leg] || new THREE.Vector3(), !!truth.contact[leg]);
    if (lastPlan && lastPlan.n > 0) {
      const f = new THREE.Vector3(...lastPlan.f_W[0].slice(3 * leg, 3 * leg + 3));
      setArrow(planArrows[leg], foot, f, !!lastPlan.contact[0][leg]);
    }
  }
}

const tmpMatrix = new THREE.Matrix4();
const tmpQuat = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), Math.PI / 2);
const tmpColor = new THREE.Color();

function onPlan(m) {
  if (m.n <= 0 || m.x.length === 0) return;
  lastPlan = m;
  const n = Math.min(m.n, MAX_SEGMENTS);
  const pos = comPath.geometry.attributes.position;
  for (let k = 0; k < n; k++) {
    pos.setXYZ(k, m.x[k][0], m.x[k][1], m.x[k][2]);
    comKnots.setMatrixAt(k, tmpMatrix.makeTranslation(m.x[k][0], m.x[k][1], m.x[k][2]));
  }
  pos.needsUpdate = true;
  comPath.geometry.setDrawRange(0, n);
  comKnots.count = n;
  comKnots.instanceMatrix.needsUpdate = true;
  let c = 0;
  for (let k = 0; k < n; k++) {
    for (let leg = 0; leg < 4; leg++) {
      if (!m.contact[k][leg]) continue;
      const p = new THREE.Vector3(m.x[k][0] + m.r_W[k][3 * leg], m.x[k][1] + m.r_W[k][3 * leg + 1],
        m.x[k][2] + m.r_W[k][3 * leg + 2]);
      tmpMatrix.compose(p, tmpQuat, new THREE.Vector3(1, 1, 1));
      footsteps.setMatrixAt(c, tmpMatrix);
      footsteps.setColorAt(c, tmpColor.setHex(LEG_COLORS[leg]));
      c++;
    }
  }
  footsteps.count = c;
  footsteps.instanceMatrix.needsUpdate = true;
  if (footsteps.instanceColor) footsteps.instanceColor.needsUpdate = true;
  state.footstepMarkers = c;
  state.comPathPoints = n;
  updateArrows();
}

// --- side plots --------------------------------------------------------------------------------------------
class Plot {
  constructor(id, series, fixedRange) {
    this.canvas = document.getElementById(id);
    this.ctx = this.canvas.getContext('2d');
    this.series = series;            // [{name, color}]
    this.data = Object.fromEntries(series.map(s => [s.name, []]));
    this.fixedRange = fixedRange;
  }
  push(name, t, v) {
    if (v === null || v === undefined || !isFinite(v)) return;
    const d = this.data[name];
    if (d.length && t < d[d.length - 1][0]) d.length = 0;     // time went back (a loop, a seek)
    d.push([t, v]);
    while (d.length && d[0][0] < t - PLOT_WINDOW_S) d.shift();
  }
  clear() { for (const k in this.data) this.data[k].length = 0; }
  draw() {
    const { ctx, canvas } = this, W = canvas.width, H = canvas.height;
    ctx.clearRect(0, 0, W, H);
    let tMax = -Infinity, lo = Infinity, hi = -Infinity;
    for (const k in this.data) for (const [t, v] of this.data[k]) { tMax = Math.max(tMax, t); lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!isFinite(tMax)) return;
    if (this.fixedRange) { lo = Math.min(lo, this.fixedRange[0]); hi = Math.max(hi, this.fixedRange[1]); }
    if (hi - lo < 1e-6) { hi += 0.5; lo -= 0.5; }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const x = t => (t - (tMax - PLOT_WINDOW_S)) / PLOT_WINDOW_S * (W - 36) + 34;
    const y = v => H - 4 - (v - lo) / (hi - lo) * (H - 8);
    ctx.strokeStyle = '#333'; ctx.fillStyle = '#888'; ctx.font = '10px sans-serif';
    for (const v of [lo + pad, (lo + hi) / 2, hi - pad]) {
      ctx.beginPath(); ctx.moveTo(34, y(v)); ctx.lineTo(W, y(v)); ctx.stroke();
      ctx.fillText(v.toFixed(Math.abs(hi - lo) < 3 ? 2 : 0), 2, y(v) + 3);
    }
    for (const s of this.series) {
      const d = this.data[s.name];
      ctx.strokeStyle = s.color; ctx.lineWidth = 1.5; ctx.beginPath();
      d.forEach(([t, v], i) => (i ? ctx.lineTo(x(t), y(v)) : ctx.moveTo(x(t), y(v))));
      ctx.stroke();
    }
  }
}
const plots = {
  v: new Plot('plot-v', [{ name: 'cmd', color: '#f0c040' }, { name: 'est', color: '#4fc3f7' }, { name: 'true', color: '#e0e0e0' }], [0, 0.5]),
  rp: new Plot('plot-rp', [{ name: 'roll', color: '#ef5350' }, { name: 'pitch', color: '#66bb6a' }], [-2, 2]),
  solve: new Plot('plot-solve', [{ name: 'solve', color: '#ce93d8' }], [0, 10]),
};
function clearPlots() { for (const p of Object.values(plots)) p.clear(); }

function forwardVelocity(vW, yaw) { return Math.cos(yaw) * vW[0] + Math.sin(yaw) * vW[1]; }
function yawOfQuat(q) { const [w, x, y, z] = q; return Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)); }

// --- contacts panel ----------------------------------------------------------------------------------------
const contactsEl = document.getElementById('contacts');
const contactBars = [];
['FR', 'FL', 'BR', 'BL'].forEach((name, leg) => {
  const el = document.createElement('div');
  el.className = 'leg';
  el.innerHTML = `<div class="bar"><div style="height:0%;background:#${LEG_COLORS[leg].toString(16).padStart(6, '0')}"></div></div>${name} <span class="dot"></span>`;
  contactsEl.appendChild(el);
  contactBars.push({ bar: el.querySelector('.bar > div'), dot: el.querySelector('.dot') });
});

// --- messages ----------------------------------------------------------------------------------------------
const countsEl = document.getElementById('counts');
let lastControllerStatus = null;
const MODE_NAMES = ['passive', 'stand_up', 'stand', 'locomotion', 'damping'];

function handleFrame(f) {
  state.frames++;
  state.received[f.channel] = (state.received[f.channel] || 0) + 1;
  const m = f.msg;
  switch (f.channel) {
    case 'VIEWER_INFO': onInfo(m); break;
    case 'VIEWER_STATUS': state.status = m; showCounts(); break;
    case 'VIEWER_REPLAY': onReplay(m); break;
    case 'VIEWER_ERROR': state.errors.push(m.error); if (state.errors.length > 20) state.errors.shift(); showCounts(); break;
    case 'SIM_TRUTH':
      state.truthReceived = true;
      if (m.v_W[0] !== null) state.truthSpeed = Math.hypot(m.v_W[0], m.v_W[1]);
      state.truthTime = m.utime * 1e-6;
      onTruth(m, f.legs_B);
      if (m.v_W[0] !== null) plots.v.push('true', f.t, forwardVelocity(m.v_W, yawOfQuat(m.quat_WB)));
      for (let leg = 0; leg < 4; leg++) contactBars[leg].dot.style.background = m.contact[leg] ? '#76ff03' : '#444';
      break;
    case 'STATE_ESTIMATE':
      state.stateReceived = true;
      onEstimate(m);
      plots.v.push('est', f.t, forwardVelocity(m.v_W, m.rpy[2]));
      plots.rp.push('roll', f.t, m.rpy[0] * 180 / Math.PI);
      plots.rp.push('pitch', f.t, m.rpy[1] * 180 / Math.PI);
      break;
    case 'CONTACT_ESTIMATE':
      for (let leg = 0; leg < 4; leg++) contactBars[leg].bar.style.height = `${100 * (m.p_contact[leg] || 0)}%`;
      break;
    case 'RPC_PLAN':
      state.planReceived = true;
      onPlan(m);
      plots.solve.push('solve', f.t, m.solve_time_ms);
      break;
    case 'OPERATOR_CMD':
      state.lastCommand = { seq: m.seq, mode: m.mode, gait: m.gait, estop: m.estop, vx: m.v_des_B[0] };
      plots.v.push('cmd', f.t, m.estop || m.mode !== 3 ? 0 : m.v_des_B[0]);
      break;
    case 'CONTROLLER_STATUS':
      lastControllerStatus = m;
      state.controllerMode = m.mode; state.controllerGait = m.gait;
      document.getElementById('ctrl-status').textContent =
        `${MODE_NAMES[m.mode] || m.mode} ${m.gait} · RPC ${m.rpc_rate_hz.toFixed(0)} Hz · ${m.message || ''}`;
      break;
  }
}

function onInfo(info) {
  state.info = info;
  document.getElementById('source').textContent = `${info.mode}: ${info.source || ''} · ${info.robot.name} · ${info.terrain.name}`;
  buildTerrain(info.terrain);
  buildRobot(info.robot);
  document.getElementById('replay').classList.toggle('hidden', info.mode !== 'replay');
  document.getElementById('control').classList.toggle('hidden', !info.control);
  if (info.mode === 'replay') {
    document.getElementById('seek').max = info.duration;
    // ?t=SECONDS&paused=1 opens a replay at that moment (docs/viewer.md's screenshot is taken so).
    const q = new URLSearchParams(location.search);
    if (q.has('t')) send({ type: 'replay', action: 'seek', value: parseFloat(q.get('t')) });
    if (q.get('paused') === '1') send({ type: 'replay', action: 'pause' });
  }
  if (info.control && info.limits) {
    for (const [id, key] of [['vx', 'vx'], ['vy', 'vy'], ['yaw', 'yaw_rate']]) {
      const el = document.getElementById(id);
      el.min = info.limits[key][0]; el.max = info.limits[key][1];
    }
  }
  clearPlots();
}

let seeking = false;
function onReplay(r) {
  state.replay = r;
  if (r.looped || r.seeking) clearPlots();
  document.getElementById('play').textContent = r.playing ? 'pause' : 'play';
  document.getElementById('time').textContent = `${r.t.toFixed(1)} / ${r.duration.toFixed(1)} s${r.loops ? ` · loop ${r.loops}` : ''}`;
  if (!seeking) document.getElementById('seek').value = r.t;
  document.getElementById('speed').value = String(r.speed);
}

function showCounts() {
  const s = state.status;
  if (!s) return;
  const bad = Object.entries(s.undecodable || {}).map(([c, n]) => `${c} ${n}`).join(', ') || 'none';
  const nan = Object.entries(s.non_finite || {}).map(([c, n]) => `${c} ${n}`).join(', ') || 'none';
  const unk = Object.entries(s.unknown_channels || {}).map(([c, n]) => `${c} ${n}`).join(', ') || 'none';
  countsEl.textContent = `messages ${s.received} · undecodable: ${bad}\nnon-finite: ${nan} · unknown channels: ${unk}` +
    `\ndropped frames ${s.dropped_frames} · refused requests ${s.refused.host + s.refused.origin}` +
    (state.errors.length ? `\nlast page error: ${state.errors[state.errors.length - 1]}` : '');
}

// --- connection: reconnects by itself ----------------------------------------------------------------------
let ws = null, retryMs = 250;
function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
  ws = new WebSocket(url);
  ws.onopen = () => {
    state.connected = true; state.connects++; retryMs = 250;
    const el = document.getElementById('conn'); el.textContent = 'connected'; el.className = 'badge on';
    ws.send(JSON.stringify({ type: 'hello' }));
  };
  ws.onmessage = ev => {
    try { handleFrame(JSON.parse(ev.data)); } catch (e) { state.errors.push(String(e)); }
  };
  ws.onclose = () => {
    state.connected = false;
    const el = document.getElementById('conn'); el.textContent = 'reconnecting'; el.className = 'badge off';
    setTimeout(connect, retryMs);
    retryMs = Math.min(2000, retryMs * 2);
  };
}
function send(obj) { if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(obj)); }
connect();

// --- replay controls ---------------------------------------------------------------------------------------
document.getElementById('play').onclick = () => send({ type: 'replay', action: state.replay && state.replay.playing ? 'pause' : 'play' });
const seekEl = document.getElementById('seek');
seekEl.oninput = () => { seeking = true; };
seekEl.onchange = () => { seeking = false; send({ type: 'replay', action: 'seek', value: parseFloat(seekEl.value) }); };
document.getElementById('speed').onchange = ev => send({ type: 'replay', action: 'speed', value: parseFloat(ev.target.value) });

// --- operator controls (only when the server has them on) -------------------------------------------------
// The page sends the whole command every 100 ms as its heartbeat, and at once on every change.
const command = { vx: 0, vy: 0, yaw_rate: 0, gait: 'trot' };
export function sendCommand(extra = {}) {
  if (!state.info || !state.info.control) return;
  send({ type: 'command', vx: command.vx, vy: command.vy, yaw_rate: command.yaw_rate, ...extra });
}
export function estop() { sendCommand({ estop: true }); }
window.viewerControls = { sendCommand, estop };
for (const [id, key] of [['vx', 'vx'], ['vy', 'vy'], ['yaw', 'yaw_rate']]) {
  const el = document.getElementById(id);
  el.oninput = () => { command[key] = parseFloat(el.value); document.getElementById(`${id}-v`).textContent = command[key].toFixed(2); sendCommand(); };
}
document.getElementById('zero').onclick = () => {
  for (const [id, key] of [['vx', 'vx'], ['vy', 'vy'], ['yaw', 'yaw_rate']]) {
    command[key] = 0; document.getElementById(id).value = 0; document.getElementById(`${id}-v`).textContent = '0.00';
  }
  sendCommand();
};
document.getElementById('gait').onchange = ev => { command.gait = ev.target.value; sendCommand({ gait: command.gait }); };
for (const b of document.querySelectorAll('[data-mode]')) {
  b.onclick = () => {
    const mode = b.dataset.mode;
    if (mode !== 'locomotion') document.getElementById('zero').onclick();
    sendCommand(mode === 'locomotion' ? { mode, gait: command.gait } : { mode });
  };
}
document.getElementById('estop').onclick = estop;
document.getElementById('release').onclick = () => sendCommand({ release: true });
window.addEventListener('keydown', ev => { if (ev.code === 'Space' && state.info && state.info.control) { ev.preventDefault(); estop(); } });
setInterval(() => sendCommand(), 100);

// --- camera follow and render loop -------------------------------------------------------------------------
const followEl = document.getElementById('follow');
let lastFrameMs = performance.now();
function renderOnce() {
  const now = performance.now();
  const alpha = 1 - Math.exp(-(now - lastFrameMs) / 150);     // follows within ~0.3 s at any frame rate
  lastFrameMs = now;
  if (followEl.checked && robot.group.visible && robot.trunk) {
    const goal = robot.trunk.position.clone();
    goal.z = Math.max(goal.z, 0.1);
    const step = goal.sub(controls.target).multiplyScalar(alpha);
    controls.target.add(step);
    camera.position.add(step);            // keeps the orbit's offset: the view moves with the robot
  }
  controls.update();
  renderer.render(scene, camera);
  state.renders++;
}
window.viewerRender = () => { renderOnce(); for (const p of Object.values(plots)) p.draw(); };
function animate() {
  requestAnimationFrame(animate);
  renderOnce();
  if (state.renders % 6 === 0) for (const p of Object.values(plots)) p.draw();
}
animate();
