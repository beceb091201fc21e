// The page of `graspsim serve`: a three.js view of the scene and the controls of the session.
// Everything it knows comes from the JSON API (README "serve"); it keeps no results of its own.
// Frames: the world is z-up; the part's group sits at the part pose, and everything the API
// gives in the part frame (approach, hands, contacts, shake motion) is a child of it.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);

// what the tests read (window.graspsim.state) and call (project)
const state = {
  ready: false, colour: 'none', approach: null, grip: '', side: 'right', size: '',
  second: null,        // a two-hand scene: { approach, grip, side, size } of its second hand
  active: 'first',     // the hand that clicks, drags and the tilt sliders set
  look: 'links',       // the grasp's hand as its link shapes or its skin
  plan: { state: 'idle' }, grasps: [], selected: null, shake: null, replaying: false,
  saved: null, error: '',
};

async function api(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  const res = await fetch(path, init);
  const json = await res.json().catch(() => ({ error: `HTTP ${res.status}` }));
  if (!res.ok) {
    state.error = json.error || `HTTP ${res.status}`;
    $('message').textContent = state.error;
    throw new Error(state.error);
  }
  state.error = '';
  $('message').textContent = '';
  return json;
}

// ---- three.js view -------------------------------------------------------------------------------

const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0xe9ecf1);
const camera = new THREE.PerspectiveCamera(35, 1, 0.001, 100);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, renderer.domElement);
// drawn on demand (software WebGL in the tests: a frame of a skinned hand is not free)
let dirty = true;
const redraw = () => { dirty = true; };
controls.addEventListener('change', redraw);
scene3.add(new THREE.HemisphereLight(0xffffff, 0x8890a0, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(1, -2, 3);
scene3.add(sun);

const partGroup = new THREE.Group();   // at the part pose: children are in the part frame
scene3.add(partGroup);
const partMaterial = new THREE.MeshStandardMaterial({ color: 0x9eadc4, metalness: 0.1, roughness: 0.6,
                                                       side: THREE.DoubleSide });
const colourMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.8,
                                                         side: THREE.DoubleSide });
const skinMaterial = new THREE.MeshStandardMaterial({ color: 0xe3b799, roughness: 0.7 });
let partMesh = null, colourMesh = null, replayPart = null;
const approachGroup = new THREE.Group();         // the first hand's arrow and start hand
const secondApproachGroup = new THREE.Group();   // the second hand's
const approachGroups = { first: approachGroup, second: secondApproachGroup };
const arrowColours = { first: 0xd42020, second: 0x1d5fd0 };
const suggestionGroup = new THREE.Group();
const handGroup = new THREE.Group();
partGroup.add(approachGroup, secondApproachGroup, suggestionGroup, handGroup);
let scale = 0.1;  // m: the part's size
let glyph = 0.1;  // m: the size of arrows, cones and balls: the part's, at most a hand's scale

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  redraw();
}
window.addEventListener('resize', resize);

function setPose(object, pose) {
  const [x, y, z] = pose.position;
  const [qw, qx, qy, qz] = pose.quaternion;
  object.position.set(x, y, z);
  object.quaternion.set(qx, qy, qz, qw);
}

function geometry(mesh, colours) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(mesh.vertices, 3));
  if (colours) g.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  g.setIndex(mesh.triangles);
  g.computeVertexNormals();
  return g;
}

function clear(group) {
  while (group.children.length) {
    const c = group.children.pop();
    c.traverse((o) => o.geometry && o.geometry.dispose());
  }
}

function arrow(tip, dir, length, colour) {
  const d = new THREE.Vector3(...dir).normalize();
  const tail = new THREE.Vector3(...tip).addScaledVector(d, -length);
  return new THREE.ArrowHelper(d, tail, length, colour, 0.25 * length, 0.12 * length);
}

// turns the camera's target to the centre of a world box and moves it along its current line
// of sight until the box fills about the view's height
function frameOn(box) {
  if (box.isEmpty()) return;
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length();
  const distance = 0.75 * size / Math.tan(camera.fov * Math.PI / 360);
  const dir = camera.position.clone().sub(controls.target).normalize();
  controls.target.copy(centre);
  camera.position.copy(centre).addScaledVector(dir, distance);
  redraw();
}

function render() {
  controls.update();
  renderer.render(scene3, camera);
  dirty = false;
}

// ---- scene ---------------------------------------------------------------------------------------

let info = null;

async function loadScene() {
  info = await api('GET', '/api/scene');
  $('scene-name').textContent = `${info.name} (${info.units})`;
  const meshes = await api('GET', '/api/meshes');
  setPose(partGroup, info.part.pose);
  partMesh = new THREE.Mesh(geometry(meshes.part), partMaterial);
  partGroup.add(partMesh);
  meshes.obstacles.forEach((o, i) => {
    const m = new THREE.Mesh(geometry(o), new THREE.MeshStandardMaterial({
      color: 0xc9c2b6, transparent: true, opacity: 0.35, depthWrite: false, side: THREE.DoubleSide }));
    setPose(m, info.obstacles[i].pose);
    m.name = o.name;
    scene3.add(m);
  });
  // the assembly path: the part's outline at every pose and the line its origin follows
  if (info.assembly_path.length) {
    const ghost = new THREE.MeshBasicMaterial({ color: 0x3a7bd5, transparent: true, opacity: 0.08,
                                                depthWrite: false });
    const points = [];
    for (const pose of info.assembly_path) {
      const m = new THREE.Mesh(partMesh.geometry, ghost);
      setPose(m, pose);
      scene3.add(m);
      points.push(new THREE.Vector3(...pose.position));
    }
    scene3.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
                              new THREE.LineBasicMaterial({ color: 0x1c4fa0 })));
  }
  // frame the part
  const lo = new THREE.Vector3(...info.part.bounds_min), hi = new THREE.Vector3(...info.part.bounds_max);
  scale = lo.distanceTo(hi);
  glyph = Math.min(scale, 0.3);
  const centre = partGroup.localToWorld(lo.clone().add(hi).multiplyScalar(0.5));
  controls.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(1.2, -1.6, 1.1).multiplyScalar(scale * 1.9));
  camera.near = scale / 100;
  camera.far = scale * 100;
  camera.updateProjectionMatrix();

  // hand and grips
  state.side = info.hand.side;
  state.size = info.hand.size;
  $('side').value = info.hand.side;
  $('size').innerHTML = '<option value="">model size</option>' + info.hand.percentiles.map(
    (p) => `<option value="${p.name}">${p.name} (${Math.round(p.length_m * 1000)} mm)</option>`).join('');
  $('size').value = info.hand.size;
  if (info.planner.time_s) $('time-budget').value = info.planner.time_s;
  await loadGrips(info.grip);
  if (info.second_hand) {
    // a two-hand scene: the second hand's point, tilt and grip; pairs plan with a sample count
    const h = info.second_hand;
    state.second = { approach: null, grip: h.grip, side: h.hand.side, size: h.hand.size };
    $('pick-hand-row').hidden = false;
    $('second-approach-point').hidden = false;
    $('second-hand-row').hidden = false;
    $('second-hand-side').textContent = `${h.hand.side}, ${h.hand.size || 'model size'}`;
    $('second-grip').innerHTML = h.grips.map((g) => `<option>${g}</option>`).join('');
    $('second-grip').value = h.grip;
    $('time-budget-label').hidden = true;
    $('samples-label').hidden = false;
    if (info.planner.grasps) $('samples').value = info.planner.grasps;
    if (h.approach) showApproach(h.approach, 'second');
  }
  if (info.approach) showApproach(info.approach, 'first');
  if (info.approach) showStartHand().catch(() => {});
  redraw();
  const status = info.plan;
  state.plan = status;
}

async function loadGrips(selected) {
  const g = await api('GET', '/api/grips');
  state.grip = selected || g.selected;
  $('grips').innerHTML = '';
  for (const grip of g.grips) {
    const div = document.createElement('div');
    div.className = 'grip' + (grip.name === state.grip ? ' selected' : '');
    div.dataset.name = grip.name;
    div.title = grip.description;
    div.innerHTML = `<img alt="${grip.name}" src="${grip.thumbnail}?side=${state.side}"><span>${grip.name}</span>`;
    div.addEventListener('click', () => chooseGrip(grip.name));
    $('grips').appendChild(div);
  }
}

async function chooseGrip(name) {
  const r = await api('POST', '/api/grip', { name });
  state.grip = r.grip;
  for (const d of document.querySelectorAll('.grip')) d.classList.toggle('selected', d.dataset.name === r.grip);
  if (state.approach) showStartHand().catch(() => {});
}

async function chooseSecondGrip(name) {
  const r = await api('POST', '/api/grip', { name, hand: 'second' });
  state.second.grip = r.grip;
  $('second-grip').value = r.grip;
  showStartHand().catch(() => {});
}

async function chooseHand() {
  const body = { side: $('side').value };
  if ($('size').value) body.size = $('size').value;
  const r = await api('POST', '/api/hand', body);
  state.side = r.hand.side;
  state.size = r.hand.size;
  await loadGrips(state.grip);
  if (state.approach) showStartHand().catch(() => {});
}

// ---- colouring -----------------------------------------------------------------------------------

const colourCache = {};

async function chooseColour(method) {
  state.colour = method;
  clear(suggestionGroup);
  if (colourMesh) { partGroup.remove(colourMesh); colourMesh = null; }
  $('legend').hidden = method === 'none';
  $('suggestions').innerHTML = '';
  redraw();
  if (method === 'none') { partMesh.visible = true; return; }
  $('message').textContent = `colouring (${method})...`;
  const c = colourCache[method] || (colourCache[method] = await api('GET', `/api/color/${method}`));
  $('message').textContent = '';
  if (state.colour !== method) return;
  colourMesh = new THREE.Mesh(geometry(c, c.colours), colourMaterial);
  partGroup.add(colourMesh);
  partMesh.visible = false;
  const stops = c.legend.map((s, i) => `rgb(${s.colour.map((v) => Math.round(v * 255)).join(',')}) ${100 * i / (c.legend.length - 1)}%`);
  $('legend-bar').style.background = `linear-gradient(to right, ${stops.join(', ')})`;
  $('legend-lo').textContent = `${Math.round(c.red_m * 1000)} mm`;
  $('legend-hi').textContent = `${Math.round(c.blue_m * 1000)} mm`;
  $('legend-title').textContent = method === 'psd' ? 'shortest distance to obstacles' : 'clearance along the normal';
  c.suggestions.forEach((s, i) => {
    const ball = new THREE.Mesh(new THREE.SphereGeometry(glyph * 0.02, 16, 12),
                                new THREE.MeshStandardMaterial({ color: 0x16a34a }));
    ball.position.set(...s.point);
    suggestionGroup.add(ball);
    const b = document.createElement('button');
    b.textContent = `suggestion ${i + 1} (${Math.round(s.min_value_m * 1000)} mm)`;
    b.addEventListener('click', () => setApproach(s.point));
    $('suggestions').appendChild(b);
  });
  redraw();
}

// ---- approach ------------------------------------------------------------------------------------

const approachOf = (which) => (which === 'second' ? state.second.approach : state.approach);
const arrowLength = () => glyph * 0.6;

// the arrow of one hand: into the part at `tip`, along `dir`; a ball at its tail is the handle
// that tilts it (dragged over the sphere of the arrow's length about the tip)
function drawArrow(which, tip, dir) {
  const group = approachGroups[which];
  for (const name of ['arrow', 'handle', 'point']) {
    const old = group.getObjectByName(name);
    if (old) { group.remove(old); old.traverse((o) => o.geometry && o.geometry.dispose()); }
  }
  const colour = arrowColours[which];
  const a = arrow(tip, dir, arrowLength(), colour);
  a.name = 'arrow';
  const dot = new THREE.Mesh(new THREE.SphereGeometry(glyph * 0.015, 16, 12),
                             new THREE.MeshStandardMaterial({ color: colour }));
  dot.position.set(...tip);
  dot.name = 'point';
  const handle = new THREE.Mesh(new THREE.SphereGeometry(glyph * 0.035, 20, 14),
                                new THREE.MeshStandardMaterial({ color: colour, emissive: 0x331111 }));
  handle.position.set(...tip).addScaledVector(new THREE.Vector3(...dir).normalize(), -arrowLength());
  handle.name = 'handle';
  handle.userData.which = which;
  group.add(a, dot, handle);
  redraw();
}

function showSliders(tilt) {
  $('tilt-a').value = tilt[0]; $('tilt-a-out').textContent = Number(tilt[0]).toFixed(0);
  $('tilt-b').value = tilt[1]; $('tilt-b-out').textContent = Number(tilt[1]).toFixed(0);
}

function showApproach(a, which = 'first') {
  if (which === 'second') state.second.approach = a; else state.approach = a;
  drawArrow(which, a.snapped, a.arrow);
  const text = `point (${a.snapped.map((v) => (v * 1000).toFixed(1)).join(', ')}) mm, ` +
    `tilt ${a.tilt_deg.map((v) => v.toFixed(0)).join(', ')} deg`;
  if (which === 'second') $('second-approach-point').textContent = `second hand: ${text}`;
  else $('approach-point').textContent = (state.second ? 'first hand: ' : '') + text;
  if (which === state.active) showSliders(a.tilt_deg);
}

async function setApproach(point, which = state.active,
                           tilt = [Number($('tilt-a').value), Number($('tilt-b').value)]) {
  const body = { point, tilt_deg: tilt };
  if (which === 'second') body.hand = 'second';
  const r = await api('POST', '/api/approach', body);
  clear(handGroup);  // a new approach: the grasp shown no longer belongs to it
  state.selected = null;
  stopReplay();
  showApproach(r.approach, which);
  showStartHand().catch(() => {});
}

// the tilt [about x, about y] (degrees) that turns the untilted direction u into v, as the
// planner tilts (d = Ry(b) Rx(a) u, planner::TiltApproach): b from the x components (Rx keeps
// x), then a from the y-z angles; of the two solutions the smaller, null when none is within
// the sliders' +-80 degrees
function solveTilt(u, v) {
  const R = Math.hypot(v[0], v[2]);
  const phi = Math.atan2(v[2], v[0]);
  const wrap = (t) => Math.atan2(Math.sin(t), Math.cos(t));
  const c = Math.acos(Math.max(-1, Math.min(1, R > 1e-12 ? u[0] / R : 0)));
  let best = null;
  for (const bb of [c - phi, -c - phi]) {
    const b = wrap(bb);
    // w = Ry(-b) v
    const w = [Math.cos(b) * v[0] - Math.sin(b) * v[2], v[1], Math.sin(b) * v[0] + Math.cos(b) * v[2]];
    const a = wrap(Math.atan2(w[2], w[1]) - Math.atan2(u[2], u[1]));
    const deg = [a * 180 / Math.PI, b * 180 / Math.PI];
    if (Math.max(Math.abs(deg[0]), Math.abs(deg[1])) > 80) continue;
    if (!best || Math.hypot(...deg) < Math.hypot(...best)) best = deg;
  }
  return best;
}

// the direction Ry(b) Rx(a) u (tilt in degrees), as planner::TiltApproach
function tiltDirection(u, tilt) {
  const a = tilt[0] * Math.PI / 180, b = tilt[1] * Math.PI / 180;
  const r = [u[0], Math.cos(a) * u[1] - Math.sin(a) * u[2], Math.sin(a) * u[1] + Math.cos(a) * u[2]];
  return [Math.cos(b) * r[0] + Math.sin(b) * r[2], r[1], -Math.sin(b) * r[0] + Math.cos(b) * r[2]];
}

// the open hands where the planner starts their approach (see-through)
const ghostSkin = new THREE.MeshStandardMaterial({ color: 0xe3b799, transparent: true, opacity: 0.35,
                                                   depthWrite: false });
async function showStartHand() {
  if (!state.grip) return;
  const h = await api('GET', '/api/hand/start');
  const meshes = { first: h.hand, second: h.second_hand };
  for (const which of ['first', 'second']) {
    const group = approachGroups[which];
    const old = group.getObjectByName('start-hand');
    if (old) { group.remove(old); old.geometry.dispose(); }
    if (!meshes[which]) continue;
    const m = new THREE.Mesh(geometry(meshes[which]), ghostSkin);
    m.name = 'start-hand';
    m.visible = !state.selected;
    group.add(m);
  }
  state.startHands = Object.values(approachGroups).filter((g) => g.getObjectByName('start-hand')).length;
  redraw();
}

function rayAt(event) {
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1,
                                -((event.clientY - rect.top) / rect.height) * 2 + 1);
  const ray = new THREE.Raycaster();
  ray.setFromCamera(ndc, camera);
  return ray;
}

function pickPart(event) {
  const target = colourMesh || partMesh;
  const hit = rayAt(event).intersectObject(target, false)[0];
  if (!hit) return;
  const p = partGroup.worldToLocal(hit.point.clone());
  setApproach([p.x, p.y, p.z]).catch(() => {});
}

// dragging an arrow's handle: the pointer's ray meets the sphere of the arrow's length about the
// snapped point (or, missing it, the sphere's point nearest the ray); the arrow follows live and
// the sliders with it, and letting go sets the approach with that tilt
let drag = null;

function startDrag(event) {
  const handles = Object.values(approachGroups).map((g) => g.getObjectByName('handle')).filter(Boolean)
    .filter((h) => h.visible);
  const hit = rayAt(event).intersectObjects(handles, false)[0];
  if (!hit) return false;
  const which = hit.object.userData.which;
  const a = approachOf(which);
  if (!a) return false;
  drag = { which, a, tilt: a.tilt_deg.slice(), centre: partGroup.localToWorld(new THREE.Vector3(...a.snapped)) };
  if (which !== state.active) setActive(which);
  controls.enabled = false;
  return true;
}

function moveDrag(event) {
  const ray = rayAt(event).ray;
  const sphere = new THREE.Sphere(drag.centre, arrowLength() * partGroup.getWorldScale(new THREE.Vector3()).x);
  let p = ray.intersectSphere(sphere, new THREE.Vector3());
  if (!p) {
    const q = ray.closestPointToPoint(drag.centre, new THREE.Vector3());
    p = drag.centre.clone().add(q.sub(drag.centre).setLength(sphere.radius));
  }
  const tail = partGroup.worldToLocal(p.clone());
  const d = new THREE.Vector3(...drag.a.snapped).sub(tail).normalize();
  const n = new THREE.Vector3(...drag.a.normal);
  if (d.dot(n) > -0.05) return;  // the arrow would point out of the part
  const tilt = solveTilt(n.clone().negate().toArray(), d.toArray());
  if (!tilt) return;
  drag.tilt = tilt;
  drawArrow(drag.which, drag.a.snapped, d.toArray());
  showSliders(tilt.map((v) => Math.round(v)));
}

function endDrag() {
  const { which, a, tilt } = drag;
  drag = null;
  controls.enabled = true;
  setApproach(a.snapped, which, tilt.map((v) => Math.round(v))).catch(() => {
    drawArrow(which, a.snapped, a.arrow);  // refused (422): back to the arrow the server has
    showSliders(a.tilt_deg);
  });
}

function setActive(which) {
  state.active = which;
  for (const r of document.querySelectorAll('input[name=pick-hand]')) r.checked = r.value === which;
  const a = approachOf(which);
  showSliders(a ? a.tilt_deg : [0, 0]);
}

let down = null;
// (capture: before OrbitControls' own listener, which must not start turning the view)
renderer.domElement.addEventListener('pointerdown', (e) => {
  if (startDrag(e)) { down = null; e.stopImmediatePropagation(); renderer.domElement.setPointerCapture(e.pointerId); return; }
  down = [e.clientX, e.clientY];
}, true);
renderer.domElement.addEventListener('pointermove', (e) => { if (drag) moveDrag(e); });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (drag) { endDrag(); return; }
  if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4) pickPart(e);
  down = null;
});

for (const id of ['tilt-a', 'tilt-b']) {
  $(id).addEventListener('input', () => { $(`${id}-out`).textContent = $(id).value; });
  $(id).addEventListener('change', () => {
    const a = approachOf(state.active);
    if (a) setApproach(a.snapped).catch(() => {});
  });
}
for (const r of document.querySelectorAll('input[name=pick-hand]'))
  r.addEventListener('change', () => setActive(r.value));

// ---- plan ----------------------------------------------------------------------------------------

let polling = null;

async function startPlan() {
  // pairs of a two-hand scene plan a sample count per hand (the library takes no time budget
  // for them)
  const body = state.second ? { grasps: Number($('samples').value) } : { time_s: Number($('time-budget').value) };
  state.plan = await api('POST', '/api/plan', body);
  $('plan').disabled = true;
  $('cancel').disabled = false;
  showPlan(state.plan);
  polling = setInterval(pollPlan, 250);
}

function showPlan(p) {
  const eps = p.best_epsilon == null ? '-' : p.best_epsilon.toFixed(4);
  $('plan-status').textContent = `${p.state}: ${p.samples} samples, ${p.force_closure} force closure, ` +
    `${p.usable} usable, best epsilon ${eps}, ${p.seconds.toFixed(1)} s` +
    (p.error ? `\n${p.error}` : '') + (p.summary && p.summary.diagnosis ? `\n${p.summary.diagnosis}` : '');
  $('plan-progress').value = p.time_s ? Math.min(1, p.seconds / p.time_s)
    : p.grasps ? Math.min(1, p.samples / p.grasps) : 0;
}

async function pollPlan() {
  const p = await api('GET', '/api/plan');
  state.plan = p;
  showPlan(p);
  if (p.state === 'running') return;
  clearInterval(polling);
  $('plan').disabled = false;
  $('cancel').disabled = true;
  $('plan-progress').value = 1;
  if (p.summary) await loadGrasps();
}

async function loadGrasps() {
  const g = await api('GET', '/api/grasps');
  state.grasps = g.grasps;
  $('grasp-count').textContent = `(${g.groups} distinct of ${g.usable} usable, by ${g.rank_by})`;
  const f = (v, d) => (v == null ? '-' : v.toFixed(d));
  $('grasps').tBodies[0].innerHTML = g.grasps.map((r) => `<tr data-id="${r.id}">
    <td>${r.rank}</td><td>${r.id}</td><td>${f(r.epsilon, 4)}</td><td>${r.volume == null ? '-' : r.volume.toExponential(2)}</td>
    <td>${f(r.natural, 2)}</td><td>${f(r.task, 2)}</td>
    <td class="${r.shake ? (r.shake.passed ? 'pass' : 'fail') : ''}">${r.shake ? (r.shake.passed ? 'held' : 'fell') : ''}</td></tr>`).join('');
  for (const tr of $('grasps').tBodies[0].rows) tr.addEventListener('click', () => showGrasp(Number(tr.dataset.id)));
}

// ---- a grasp: hand, contacts, friction cones; shake and replay ------------------------------------

async function showGrasp(id) {
  stopReplay();
  const look = $('skin').checked ? 'skin' : 'hand';
  const [g, h] = await Promise.all([api('GET', `/api/grasps/${id}`), api('GET', `/api/grasps/${id}/${look}`)]);
  state.selected = g;
  state.look = h.look;
  state.shake = null;
  state.hands = h.second_hand ? 2 : 1;
  state.handTriangles = h.hand.triangles.length / 3 + (h.second_hand ? h.second_hand.triangles.length / 3 : 0);
  for (const group of Object.values(approachGroups)) {
    const ghost = group.getObjectByName('start-hand');
    if (ghost) ghost.visible = false;  // the grasp's hands replace the start poses
  }
  clear(handGroup);
  handGroup.add(new THREE.Mesh(geometry(h.hand), skinMaterial));
  if (h.second_hand) handGroup.add(new THREE.Mesh(geometry(h.second_hand), skinMaterial));
  const cone = Math.atan(g.mu);
  for (const c of g.contact_points) {
    const ball = new THREE.Mesh(new THREE.SphereGeometry(glyph * 0.012, 12, 10),
                                new THREE.MeshStandardMaterial({ color: 0x0f8a2e }));
    ball.position.set(...c.point);
    handGroup.add(ball);
    // friction cone: apex at the contact, opening out of the part (along -normal)
    const height = glyph * 0.12;
    const geom = new THREE.ConeGeometry(height * Math.tan(cone), height, 24, 1, true);
    geom.translate(0, -height / 2, 0);  // apex at the origin, opening along -y
    const m = new THREE.Mesh(geom, new THREE.MeshStandardMaterial({ color: 0xf2c01a, transparent: true,
                                                                     opacity: 0.5, side: THREE.DoubleSide }));
    m.position.set(...c.point);
    m.quaternion.setFromUnitVectors(new THREE.Vector3(0, -1, 0), new THREE.Vector3(...c.normal).negate());
    handGroup.add(m);
  }
  for (const tr of $('grasps').tBodies[0].rows) tr.classList.toggle('selected', Number(tr.dataset.id) === id);
  frameOn(new THREE.Box3().setFromObject(handGroup));
  $('grasp-detail').textContent = `grasp ${g.id} (${g.grip}, roll ${g.roll_deg.toFixed(0)} deg): epsilon ${g.epsilon.toFixed(4)}, ` +
    `${g.contact_points.length} contacts, mu ${g.mu} (cones ${g.cone_half_angle_deg.toFixed(1)} deg), ` +
    `palm gap ${g.palm_gap_mm.toFixed(1)} mm` +
    (g.pair ? `\npair of first-hand sample ${g.pair.first.id} and second-hand sample ${g.pair.second.id}, ` +
              `hands ${g.pair.hand_gap_mm.toFixed(1)} mm apart` : '') +
    (g.shake ? `\nshake: ${g.shake.verdict}` : '');
  $('shake').disabled = false;  // a pair is shaken with both hands (as graspsim shake)
  $('replay').disabled = true;
  redraw();
  $('replay-time').disabled = true;
  $('shake-status').textContent = '';
}

async function shake() {
  const id = state.selected.id;
  $('shake').disabled = true;
  $('shake-status').textContent = 'shaking...';
  try {
    const s = await api('POST', `/api/grasps/${id}/shake`);
    state.shake = s;
    const o = s.outcome;
    $('shake-status').innerHTML = `<span class="${o.passed ? 'pass' : 'fail'}">${o.verdict}</span> ` +
      `(${s.frames.length} frames, ${o.collision_shape})`;
    $('replay').disabled = false;
    $('replay-time').disabled = false;
    $('replay-time').max = s.frames[s.frames.length - 1].t_s;
    await loadGrasps();
    for (const tr of $('grasps').tBodies[0].rows) tr.classList.toggle('selected', Number(tr.dataset.id) === id);
    startReplay();
  } finally {
    $('shake').disabled = false;
  }
}

let replayStart = 0;

function showFrame(t) {
  const frames = state.shake.frames;
  let k = 0;
  while (k + 1 < frames.length && frames[k + 1].t_s <= t) ++k;
  const f = frames[k];
  if (!replayPart) {
    replayPart = new THREE.Mesh(partMesh.geometry, partMaterial);
    partGroup.add(replayPart);
  }
  setPose(replayPart, f.motion);
  partMesh.visible = false;
  if (colourMesh) colourMesh.visible = false;
  const phase = state.shake.phases[f.phase];
  $('replay-time').value = t;
  state.replayFrame = k;
  $('replay').textContent = `Replay (${phase.name} ${t.toFixed(2)} s)`;
  redraw();
}

function startReplay() {
  state.replaying = true;
  replayStart = performance.now();
}

function stopReplay() {
  state.replaying = false;
  if (replayPart) { partGroup.remove(replayPart); replayPart = null; }
  if (partMesh) partMesh.visible = !colourMesh;
  if (colourMesh) colourMesh.visible = true;
  $('replay').textContent = 'Replay';
  redraw();
}

function tick() {
  if (state.replaying && state.shake) {
    const end = state.shake.frames[state.shake.frames.length - 1].t_s;
    const t = (performance.now() - replayStart) / 1000 * 2;  // twice real time
    showFrame(Math.min(t, end));
    if (t >= end) state.replaying = false;
  }
  if (dirty) render();
  requestAnimationFrame(tick);
}

// ---- save ----------------------------------------------------------------------------------------

async function save() {
  const body = state.selected ? { grasp: state.selected.id } : {};
  const r = await api('POST', '/api/save', body);
  state.saved = r;
  $('saved').textContent = `wrote to ${r.dir}:\n` + r.files.map((f) => f.split('/').pop()).join(', ');
}

// ---- wiring --------------------------------------------------------------------------------------

for (const r of document.querySelectorAll('input[name=colour]'))
  r.addEventListener('change', () => chooseColour(r.value).catch(() => {}));
$('side').addEventListener('change', () => chooseHand().catch(() => {}));
$('size').addEventListener('change', () => chooseHand().catch(() => {}));
$('second-grip').addEventListener('change', () => chooseSecondGrip($('second-grip').value).catch(() => {}));
$('skin').addEventListener('change', () => { if (state.selected) showGrasp(state.selected.id).catch(() => {}); });
$('plan').addEventListener('click', () => startPlan().catch(() => {}));
$('cancel').addEventListener('click', () => api('POST', '/api/plan/cancel').catch(() => {}));
$('shake').addEventListener('click', () => shake().catch(() => {}));
$('replay').addEventListener('click', () => startReplay());
$('replay-time').addEventListener('input', () => { state.replaying = false; showFrame(Number($('replay-time').value)); });
$('save').addEventListener('click', () => save().catch(() => {}));

window.graspsim = {
  state,
  solveTilt,
  tiltDirection,
  // CSS pixel position of a hand's arrow handle (the ball a drag tilts the arrow by)
  handle(which = 'first') {
    const h = approachGroups[which].getObjectByName('handle');
    const p = h.getWorldPosition(new THREE.Vector3()).project(camera);
    const rect = renderer.domElement.getBoundingClientRect();
    return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
  },
  // CSS pixel position (page coordinates) of a part-frame point, for tests that click it
  project(p_P) {
    const p = partGroup.localToWorld(new THREE.Vector3(...p_P)).project(camera);
    const rect = renderer.domElement.getBoundingClientRect();
    return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
  },
  // whether the part is the first thing a ray through that pixel hits (visible, not hidden)
  hitsPart(x, y) {
    const rect = renderer.domElement.getBoundingClientRect();
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((x - rect.left) / rect.width * 2 - 1, -(y - rect.top) / rect.height * 2 + 1), camera);
    const hit = ray.intersectObject(colourMesh || partMesh, false)[0];
    return hit ? partGroup.worldToLocal(hit.point.clone()).toArray() : null;
  },
};

resize();
loadScene().then(() => { state.ready = true; }).catch((e) => { $('message').textContent = String(e); });
requestAnimationFrame(tick);
