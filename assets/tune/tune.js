// The page of `peristome tune`: controls for every value of the config, a 3D view of both
// halves (three.js, vendored), the measures and a live capture, all computed by the server's
// POST /api/evaluate. A change is debounced, the request before it aborted, and the surface
// drawn first without the capture (fast) and then with it.
import * as THREE from 'three';
import { OrbitControls } from '/assets/vendor/three/OrbitControls.js';

const token = new URLSearchParams(location.search).get('token') || '';
const $ = (id) => document.getElementById(id);

// ---- state -------------------------------------------------------------------------------
const state = {
  session: null,
  text: '',          // the config text the controls show (may be invalid after a bad edit)
  undo: [],
  redo: [],
  last: null,        // the last valid evaluation (what is drawn)
  structure: '',     // which controls exist (rebuilt when it changes)
  mu: null,          // null: the config's friction
  delta: 0.05,
  colour: 'height',
  ranges: {},        // key -> [min, max, step], fixed once a slider exists
  evaluations: 0,
};
let pending = [];    // edits not yet applied to state.text
let inflight = null; // { controller, edits }
let debounce = null;
let lastKey = null;  // the control changed last (where an error is shown)

async function api(path, body, signal) {
  const response = await fetch(`/api/${path}?token=${encodeURIComponent(token)}`, {
    method: body === undefined ? 'GET' : 'POST',
    headers: body === undefined ? {} : { 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
    signal,
  });
  let data;
  try { data = await response.json(); } catch (e) { data = { error: `${response.status}: not JSON` }; }
  return { ok: response.ok, status: response.status, data };
}

// ---- evaluation --------------------------------------------------------------------------
function change(key, value) {
  lastKey = key;
  pending = pending.filter((e) => !(e.op === 'set' && e.key === key));
  pending.push({ op: 'set', key, value });
  schedule();
}

function structural(edit) {
  lastKey = null;
  pending.push(edit);
  schedule(0);
}

function schedule(ms = 30) {
  clearTimeout(debounce);
  debounce = setTimeout(run, ms);
}

async function run(historic = false) {
  // A request under way is stale: abort it, and send its edits again with the new ones.
  if (inflight) {
    inflight.controller.abort();
    pending = [...inflight.edits, ...pending];
    inflight = null;
  }
  const edits = pending;
  pending = [];
  const controller = new AbortController();
  const mine = { controller, edits };
  inflight = mine;
  const before = state.text;
  $('status').textContent = 'computing';
  const request = { config: before, mesh: true, capture: false, delta: state.delta, edits };
  if (state.mu !== null) request.mu = state.mu;
  let answer;
  try {
    answer = await api('evaluate', request, controller.signal);
  } catch (e) {
    if (e.name !== 'AbortError') showError(`the server did not answer: ${e}`);
    return;
  }
  if (inflight !== mine) return;
  inflight = null;
  const { ok, status, data } = answer;
  if (status === 409) return;
  const after = data.config ?? before;
  if (edits.length && !historic && after !== before) {
    state.undo.push(before);
    state.redo = [];
  }
  state.text = after;
  if (!ok) {
    showError(data.error || `error ${status}`);
    $('status').textContent = 'invalid: showing the last valid surface';
    updateButtons();
    return;
  }
  showError('');
  state.last = data;
  draw(data);
  $('status').textContent = `surface ${data.surface_ms.toFixed(1)} ms`;
  state.evaluations += 1;
  document.body.dataset.evaluations = state.evaluations;
  updateButtons();
  if ($('capture-on').checked) runCapture(controller);
}

async function runCapture(previous) {
  if (previous.signal.aborted) return;
  const controller = new AbortController();
  const mine = { controller, edits: [] };
  inflight = mine;
  const request = { config: state.text, mesh: true, capture: true, delta: state.delta };
  if (state.mu !== null) request.mu = state.mu;
  let answer;
  try {
    answer = await api('evaluate', request, controller.signal);
  } catch (e) {
    if (e.name !== 'AbortError') showError(`the server did not answer: ${e}`);
    return;
  }
  if (inflight !== mine) return;
  inflight = null;
  if (!answer.ok) {
    if (answer.status !== 409) showError(answer.data.error || `error ${answer.status}`);
    return;
  }
  state.last = answer.data;
  draw(answer.data);
  $('status').textContent =
    `surface ${answer.data.surface_ms.toFixed(1)} ms, capture ${answer.data.capture_ms.toFixed(1)} ms`;
  state.evaluations += 1;
  document.body.dataset.evaluations = state.evaluations;
  document.body.dataset.captured = state.evaluations;
}

function showError(message) {
  $('error').textContent = message;
  document.querySelectorAll('.row .error').forEach((e) => { e.textContent = ''; });
  if (message && lastKey) {
    const row = document.querySelector(`.row[data-key="${CSS.escape(lastKey)}"] .error`);
    if (row) row.textContent = message;
  }
}

// ---- controls ----------------------------------------------------------------------------
const fmt = (v) => Number.isFinite(v) ? Number(v.toPrecision(6)) : v;

function rangeFor(key, value, integer) {
  if (!state.ranges[key]) {
    const width = Math.max(Math.abs(value), integer ? 4 : 0.1);
    const lo = integer ? Math.max(0, Math.floor(value - width)) : value - width;
    const hi = integer ? Math.ceil(value + width) : value + width;
    state.ranges[key] = [lo, hi, integer ? 1 : (hi - lo) / 400];
  }
  const r = state.ranges[key];
  if (value < r[0]) r[0] = value;
  if (value > r[1]) r[1] = value;
  return r;
}

function row(key, label, value, { integer = false, knot = null, onChange = change } = {}) {
  const div = document.createElement('div');
  div.className = knot === null ? 'row' : 'row knot';
  div.dataset.key = key;
  const name = document.createElement('label');
  name.textContent = label;
  const [lo, hi, step] = rangeFor(key, value, integer);
  const slider = Object.assign(document.createElement('input'),
    { type: 'range', min: lo, max: hi, step, value });
  const number = Object.assign(document.createElement('input'),
    { type: 'number', step: integer ? 1 : 'any', value: fmt(value) });
  slider.dataset.key = key;
  number.dataset.key = key;
  slider.addEventListener('input', () => {
    const v = integer ? Math.round(+slider.value) : fmt(+slider.value);
    number.value = v;
    onChange(key, v);
  });
  number.addEventListener('change', () => {
    // An emptied field is no number (not 0): nothing changes until one is typed.
    const v = number.value.trim() === '' ? NaN : +number.value;
    if (!Number.isFinite(v)) return;
    const r = rangeFor(key, v, integer);
    slider.min = r[0]; slider.max = r[1]; slider.value = v;
    onChange(key, v);
  });
  div.append(name, slider, number);
  if (knot !== null) {
    const add = Object.assign(document.createElement('button'),
      { textContent: '+', title: 'Insert a knot after this one' });
    add.className = 'insert-knot';
    add.addEventListener('click', () => structural({ op: 'insert_knot', after: knot }));
    const remove = Object.assign(document.createElement('button'),
      { textContent: '\u2212', title: 'Remove this knot' });
    remove.className = 'remove-knot';
    remove.addEventListener('click', () => structural({ op: 'remove_knot', index: knot }));
    div.append(add, remove);
  }
  const error = document.createElement('div');
  error.className = 'error';
  div.append(error);
  return div;
}

function group(title, rows) {
  const set = document.createElement('fieldset');
  const legend = document.createElement('legend');
  legend.textContent = title;
  set.append(legend, ...rows);
  return set;
}

function buildControls(c) {
  const structure = JSON.stringify([c.knots.length, Object.keys(c.tables), Object.keys(c.base_curve),
    !!c.ribs, Object.keys(c.constants), c.declares.name]);
  if (structure === state.structure) {
    // Same controls: refresh their values except the one being dragged.
    for (const [key, value] of controlValues(c)) {
      document.querySelectorAll(`input[data-key="${CSS.escape(key)}"]`).forEach((input) => {
        if (input !== document.activeElement) input.value = input.type === 'number' ? fmt(value) : value;
      });
    }
    return;
  }
  state.structure = structure;
  const root = $('controls');
  root.replaceChildren();
  root.append(group(`model ${c.declares.name}`, [
    row('orientation.tilt', 'tilt phi', c.tilt),
    row('flaring.scale', 'flaring beta', c.flaring_scale),
    ...Object.entries(c.base_curve).map(([k, v]) => row(`base_curve.${k}`, `ellipse ${k}`, v)),
  ]));
  root.append(group('capture and stability', [
    row('mu', 'mu', state.mu ?? c.friction, { onChange: (k, v) => { state.mu = v; schedule(); } }),
    row('delta', 'delta', state.delta, { onChange: (k, v) => { if (v > 0) { state.delta = v; schedule(); } } }),
  ]));
  if (c.ribs) {
    root.append(group('ribs', [
      row('ribs.height', 'height eps', c.ribs.height),
      row('ribs.wavenumber', 'wavenumber', c.ribs.wavenumber),
      row('ribs.sharpness', 'sharpness m', c.ribs.sharpness, { integer: true }),
    ]));
  }
  if (Object.keys(c.constants).length) {
    root.append(group('[constants]', Object.entries(c.constants)
      .map(([k, v]) => row(`constants.${k}`, k, v))));
  }
  root.append(group('knots s (+ insert after, \u2212 remove)',
    c.knots.map((s, i) => row(`parameters.s.${i}`, `s${i}`, s, { knot: i }))));
  for (const [name, values] of Object.entries(c.tables)) {
    root.append(group(`${name}(s)`, values.map((v, i) => row(`parameters.${name}.${i}`, `${name}[${i}]`, v))));
  }
}

function controlValues(c) {
  const out = [['orientation.tilt', c.tilt], ['flaring.scale', c.flaring_scale]];
  for (const [k, v] of Object.entries(c.base_curve)) out.push([`base_curve.${k}`, v]);
  if (c.ribs) out.push(['ribs.height', c.ribs.height], ['ribs.wavenumber', c.ribs.wavenumber], ['ribs.sharpness', c.ribs.sharpness]);
  for (const [k, v] of Object.entries(c.constants)) out.push([`constants.${k}`, v]);
  c.knots.forEach((s, i) => out.push([`parameters.s.${i}`, s]));
  for (const [name, values] of Object.entries(c.tables)) values.forEach((v, i) => out.push([`parameters.${name}.${i}`, v]));
  return out;
}

// ---- results -----------------------------------------------------------------------------
function table(id, rows) {
  $(id).replaceChildren(...rows.map(([label, value, cell]) => {
    const tr = document.createElement('tr');
    const a = document.createElement('td'); a.textContent = label;
    const b = document.createElement('td'); b.textContent = value;
    if (cell) b.id = cell;
    tr.append(a, b);
    return tr;
  }));
}

const num = (v, d = 4) => (v === null || v === undefined) ? 'n/a' : Number(v).toFixed(d);

function showResults(e) {
  const m = e.measures;
  table('measures', [
    ['L', num(m.length), 'm-length'], ['W1', num(m.min_width), 'm-min-width'],
    ['W2', num(m.max_width), 'm-max-width'], ['phi (rad)', num(m.tilt), 'm-tilt'],
    ['H', num(m.rib_height), 'm-rib-height'], ['W2/L', num(m.relative_width), 'm-relative-width'],
    ['W2/W1', num(m.flaring), 'm-flaring'], ['H/W1', num(m.rib_prominence), 'm-rib-prominence'],
    ['area A', num(e.area, 6), 'm-area'], [`stable at mu = ${fmt(e.mu)}`, `${num(100 * e.stable_fraction, 2)} %`, 'm-stable'],
  ]);
  const c = e.capture;
  if (c) {
    table('capture', [
      ['seeds', `${c.seeds}`, 'c-seeds'], ['fell in', `${c.fell_in} (${num(c.percent_in, 1)} %)`, 'c-in'],
      ['fell out', `${c.fell_out} (${num(c.percent_out, 1)} %)`, 'c-out'],
      ['retained', `${c.retained} (${num(c.percent_retained, 1)} %)`, 'c-retained'],
      ['failed', `${c.failed} (${num(c.percent_failed, 1)} %)`, 'c-failed'],
      ['A_in', num(c.area_in, 6), 'c-area-in'], ['time', `${num(e.capture_ms, 1)} ms`],
    ]);
  } else if (!$('capture-on').checked) {
    table('capture', [['off', '']]);
  }
}

// ---- the 3D view -------------------------------------------------------------------------
const canvas = $('canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, alpha: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
camera.up.set(0, 0, 1);
const orbit = new OrbitControls(camera, canvas);
scene.add(new THREE.HemisphereLight(0xffffff, 0x777788, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.2);
sun.position.set(2, -3, 5);
scene.add(sun);
const geometry = new THREE.BufferGeometry();
const material = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide });
const surface = new THREE.Mesh(geometry, material);
scene.add(surface);
const seedGeometry = new THREE.BufferGeometry();
const seeds = new THREE.Points(seedGeometry, new THREE.PointsMaterial({ size: 4, sizeAttenuation: false, vertexColors: true }));
scene.add(seeds);
let framed = false;

function resize() {
  const { clientWidth: w, clientHeight: h } = $('view');
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();
(function loop() { requestAnimationFrame(loop); orbit.update(); renderer.render(scene, camera); })();

const OUTCOME = [[31, 119, 180], [214, 39, 40], [44, 160, 44], [60, 60, 60]].map((c) => c.map((v) => v / 255));
const OUTCOME_NAMES = ['in', 'out', 'retained', 'failed'];

function ramp(t) { // blue - white - red
  t = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 1));
  return t < 0.5 ? [2 * t, 2 * t, 1] : [1, 2 * (1 - t), 2 * (1 - t)];
}

function colours(mesh, e) {
  const n = mesh.height.length;
  const out = new Float32Array(3 * n);
  const mode = state.colour;
  let lo = Infinity, hi = -Infinity;
  for (const z of mesh.height) { lo = Math.min(lo, z); hi = Math.max(hi, z); }
  for (let k = 0; k < n; k++) {
    let c;
    if (mode === 'friction') {
      const f = mesh.friction_ratio[k];
      c = ramp(f === null ? 1 : 0.5 * f / Math.max(e.mu, 1e-9));
    } else if (mode === 'stable') {
      c = mesh.stable[k] ? [0.3, 0.7, 0.3] : [0.8, 0.8, 0.8];
    } else if (mode === 'outcome' && mesh.outcome) {
      c = OUTCOME[mesh.outcome[k]];
    } else {
      c = ramp(hi > lo ? (mesh.height[k] - lo) / (hi - lo) : 0.5);
    }
    out.set(c, 3 * k);
  }
  return out;
}

function legend(e) {
  const l = $('legend');
  const span = (text, rgb) => `<span style="background:rgb(${rgb.map((v) => Math.round(255 * v)).join(',')})">${text}</span>`;
  if (state.colour === 'outcome') l.innerHTML = OUTCOME.map((c, i) => span(OUTCOME_NAMES[i], c)).join('');
  else if (state.colour === 'stable') l.innerHTML = span('stable', [0.3, 0.7, 0.3]) + span('slides', [0.55, 0.55, 0.55]);
  else if (state.colour === 'friction') l.innerHTML = span('F/N = 0', ramp(0)) + span(`mu = ${fmt(e.mu)}`, [0.6, 0.6, 0.6]) + span('2 mu', ramp(1));
  else l.innerHTML = span('low z', ramp(0)) + span('high z', ramp(1));
}

function draw(e) {
  buildControls(e.controls);
  showResults(e);
  const mesh = e.mesh;
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(mesh.positions), 3));
  geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(mesh.faces), 1));
  geometry.setAttribute('color', new THREE.BufferAttribute(colours(mesh, e), 3));
  geometry.computeVertexNormals();
  geometry.computeBoundingSphere();
  if (e.seeds && $('show-seeds').checked) {
    const p = e.seeds.positions, n = p.length / 3;
    const both = new Float32Array(6 * n), colour = new Float32Array(6 * n);
    for (let k = 0; k < n; k++) {
      both.set([p[3 * k], p[3 * k + 1], p[3 * k + 2]], 3 * k);
      both.set([-p[3 * k], p[3 * k + 1], p[3 * k + 2]], 3 * (n + k));
      colour.set(OUTCOME[e.seeds.outcome[k]], 3 * k);
      colour.set(OUTCOME[e.seeds.outcome[k]], 3 * (n + k));
    }
    seedGeometry.setAttribute('position', new THREE.BufferAttribute(both, 3));
    seedGeometry.setAttribute('color', new THREE.BufferAttribute(colour, 3));
    seeds.visible = true;
  } else if (!e.seeds && $('capture-on').checked) {
    // The surface changed and its capture is coming: the old seeds stay until then.
    seeds.visible = seeds.visible && $('show-seeds').checked;
  } else {
    seeds.visible = false;
  }
  legend(e);
  if (!framed) { framed = true; view('top'); }
}

function view(name) {
  const sphere = geometry.boundingSphere;
  if (!sphere) return;
  const d = sphere.radius / Math.tan((camera.fov * Math.PI) / 360) * 1.15;
  const c = sphere.center;
  const at = { top: [0, 0, d], side: [d, 0, 0], front: [0, -d, 0] }[name];
  camera.up.set(...(name === 'top' ? [0, 1, 0] : [0, 0, 1]));
  camera.position.set(c.x + at[0], c.y + at[1], c.z + at[2]);
  orbit.target.copy(c);
  orbit.update();
}

document.querySelectorAll('[data-camera]').forEach((b) => b.addEventListener('click', () => view(b.dataset.camera)));
$('colour').addEventListener('change', () => { state.colour = $('colour').value; if (state.last) draw(state.last); });
$('show-seeds').addEventListener('change', () => { if (state.last) draw(state.last); });
$('capture-on').addEventListener('change', () => schedule(0));

// ---- history, save, download -------------------------------------------------------------
function updateButtons() {
  $('undo').disabled = state.undo.length === 0;
  $('redo').disabled = state.redo.length === 0;
}

function travel(from, to) {
  if (!from.length) return;
  to.push(state.text);
  state.text = from.pop();
  pending = [];
  lastKey = null;
  if (inflight) { inflight.controller.abort(); inflight = null; }
  run(true);
}
$('undo').addEventListener('click', () => travel(state.undo, state.redo));
$('redo').addEventListener('click', () => travel(state.redo, state.undo));
document.addEventListener('keydown', (e) => {
  if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'z' && e.target.tagName !== 'INPUT') {
    e.preventDefault();
    if (e.shiftKey) travel(state.redo, state.undo); else travel(state.undo, state.redo);
  }
});

// Edits typed or dragged but not yet applied by the server are waited for, so a save or a
// download has the text the controls show.
async function settled() {
  while (pending.length || (inflight && inflight.edits.length)) {
    await new Promise((resolve) => setTimeout(resolve, 20));
  }
}

$('save').addEventListener('click', async () => {
  $('save-status').textContent = 'saving';
  await settled();
  const { ok, data } = await api('save', { config: state.text });
  $('save-status').textContent = ok ? `saved ${data.saved}` : data.error;
  $('save-status').className = ok ? 'note' : 'error';
});

$('download').addEventListener('click', async () => {
  await settled();
  const blob = new Blob([state.text], { type: 'application/toml' });
  const a = Object.assign(document.createElement('a'), {
    href: URL.createObjectURL(blob),
    download: (state.session?.file || 'config.toml').split('/').pop().replace(/(\.toml)?$/, '.toml'),
  });
  a.click();
  URL.revokeObjectURL(a.href);
});

// ---- photo backdrop ----------------------------------------------------------------------
function placePhoto() {
  const img = $('backdrop');
  img.style.opacity = $('photo-opacity').value;
  img.style.transform = `translate(calc(-50% + ${$('photo-x').value}%), calc(-50% + ${$('photo-y').value}%)) ` +
    `scale(${$('photo-scale').value}) rotate(${$('photo-rotation').value}deg)`;
}
$('photo-file').addEventListener('change', () => {
  const file = $('photo-file').files[0];
  if (!file) return;
  const img = $('backdrop');
  img.src = URL.createObjectURL(file);
  img.style.display = 'block';
  placePhoto();
});
['photo-opacity', 'photo-scale', 'photo-x', 'photo-y', 'photo-rotation']
  .forEach((id) => $(id).addEventListener('input', placePhoto));

// ---- start -------------------------------------------------------------------------------
(async () => {
  const { ok, data } = await api('session');
  if (!ok) { showError(data.error); $('status').textContent = 'no session'; return; }
  state.session = data;
  state.text = data.text;
  $('file').textContent = data.file;
  $('save').disabled = !data.save;
  $('save').title = data.save ? `Save to ${data.save}` : 'An embedded preset: download it, or restart with --save PATH';
  updateButtons();
  run();
})();
