// The studio: a design's recipe on sliders, its cast section, its kappa(P) and its free rod in
// 3D, each recomputed by the server (`bubblecast serve`) as the sliders move. Every number
// shown is the JSON the command line prints for the same design and options; the page only
// draws it. window.studio holds the state a test or a benchmark reads.
import { drawSection, drawKappa } from '/studio/plots.js';

const S = window.studio = {
  updates: 0,            // rod shapes rendered in the 3D view
  lastUpdateMs: null,    // input event -> the rendered frame that shows its new shape [ms]
  firstPaintMs: null,    // navigation start -> the first rendered frame with the actuator [ms]
  sectionUpdates: 0,
  lastSectionMs: null,
  bendUpdates: 0,
  lastBendMs: null,
  lastSplitMs: null,     // {request, frame, render}: the last update's parts [ms]
  lastRequest: null,     // the URL of the rod request whose shape is shown
  lastRequestBody: null, // ... and its body, the design JSON sent
  design: null,          // the design as the sliders have made it
  cast: null, bend: null, rod: null,
  superseded: 0,         // requests replaced by newer ones (aborted here, or 409 there)
  errors: [],            // uncaught script errors
};
window.addEventListener('error', e => S.errors.push(String(e.message || e)));
window.addEventListener('unhandledrejection', e => S.errors.push(String(e.reason)));

const $ = id => document.getElementById(id);
const CLIENT = (crypto.randomUUID && crypto.randomUUID()) ||
  Array.from(crypto.getRandomValues(new Uint8Array(16)), b => b.toString(16).padStart(2, '0'))
    .join('');

// ---- the server's API: one request in flight per endpoint, the older aborted -------------
const inflight = {};

class ApiError extends Error {}

async function call(key, endpoint, params, body) {
  if (inflight[key]) inflight[key].abort();
  const ctl = new AbortController();
  inflight[key] = ctl;
  const qs = params ? new URLSearchParams(params).toString() : '';
  const url = `/api/${endpoint}` + (qs ? `?${qs}` : '');
  const text = body === undefined ? undefined : JSON.stringify(body);
  let resp, reply;
  try {
    resp = await fetch(url, {
      method: text === undefined ? 'GET' : 'POST', body: text, signal: ctl.signal,
      headers: Object.assign({ 'X-Bubblecast-Client': CLIENT },
                             text === undefined ? {} : { 'Content-Type': 'application/json' }),
    });
    reply = await resp.text();
  } catch (e) {
    if (e.name === 'AbortError') { S.superseded++; return null; }
    if (inflight[key] === ctl) inflight[key] = null;
    throw new ApiError(`${endpoint}: the server did not answer (${e.message})`);
  }
  if (inflight[key] !== ctl) return null;      // superseded while it was read
  inflight[key] = null;
  if (resp.status === 409) { S.superseded++; return null; }   // superseded on the server
  let data;
  try {
    data = JSON.parse(reply);
  } catch (e) {
    throw new ApiError(`${endpoint}: HTTP ${resp.status}, not JSON: ${reply.slice(0, 200)}`);
  }
  if (!resp.ok) throw new ApiError(data.error || `${endpoint}: HTTP ${resp.status}`);
  return { url, body: text, data };
}

// ---- messages and flags --------------------------------------------------------------------
const problems = {};

function problem(key, message) {
  if (message) problems[key] = message; else delete problems[key];
  const box = $('error');
  const all = [...new Set(Object.values(problems))];
  box.textContent = all.join('\n');
  box.hidden = all.length === 0;
}

function badges() {
  const flags = new Set();
  for (const r of [S.cast, S.bend, S.rod]) for (const f of (r && r.flags) || []) flags.add(f);
  const box = $('badges');
  box.replaceChildren();
  if (S.rod && S.rod.stable && S.rod.stable.length && !S.rod.stable[S.rod.stable.length - 1]) {
    const b = document.createElement('span');
    b.className = 'badge bad';
    b.textContent = 'unstable equilibrium';
    box.appendChild(b);
  }
  for (const f of flags) {
    const b = document.createElement('span');
    b.className = 'badge';
    b.dataset.flag = f;
    b.textContent = f.replace(/_/g, ' ');
    b.title = f;
    box.appendChild(b);
  }
}

// ---- the design's values, read with their units ------------------------------------------
const UNITS = { m: 1, cm: 1e-2, mm: 1e-3, um: 1e-6, 'µm': 1e-6, s: 1, min: 60, h: 3600,
                Pa: 1, kPa: 1e3, MPa: 1e6 };

function si(v) {
  if (typeof v === 'number') return v;
  if (typeof v !== 'string') return NaN;
  const m = v.trim().match(/^([-+0-9.eE]+)\s*([a-zA-Zµ]*)$/);
  if (!m) return NaN;
  const f = m[2] === '' ? 1 : UNITS[m[2]];
  return f === undefined ? NaN : parseFloat(m[1]) * f;
}

function segmentWithWait(design) {
  const segs = (design.mold && design.mold.segments) || [];
  return segs.findIndex(s => s && s.cast && s.cast.wait !== undefined);
}

// ---- controls ----------------------------------------------------------------------------
const show = {
  radius: v => `${(+v).toFixed(2)} mm`,
  ca: v => (+v).toFixed(2),
  tau_w: v => `${(+v).toFixed(0)} s (${(v / 60).toFixed(1)} min)`,
  segment_wait: v => `${(+v).toFixed(0)} s (${(v / 60).toFixed(1)} min)`,
  pressure: v => `${(+v).toFixed(1)} kPa`,
};

function shown(id) {
  $(id + '-value').textContent = show[id]($(id).value);
}

// Put a value on a slider, widening its range when the design's value lies outside it.
function place(id, v) {
  const s = $(id);
  if (!Number.isFinite(v)) return;
  if (v < +s.min) s.min = String(v);
  if (v > +s.max) s.max = String(v);
  s.value = String(v);
  shown(id);
}

function fromDesign(design) {
  const c = design.cast || {};
  const mat = typeof design.material === 'string' ? design.material
    : design.material && (design.material.name || design.material.base);
  const sel = $('material');
  if (mat && ![...sel.options].some(o => o.value === mat)) {
    const o = document.createElement('option');
    o.value = mat;
    o.textContent = mat;
    sel.appendChild(o);
  }
  if (mat) sel.value = mat;
  place('radius', +(si(c.radius) * 1e3).toPrecision(12));
  if (c.ca !== undefined) place('ca', +c.ca);
  place('tau_w', c.wait !== undefined ? si(c.wait) : 300);
  const k = segmentWithWait(design);
  $('segment-row').hidden = k < 0;
  if (k >= 0) {
    const seg = design.mold.segments[k];
    const mm = v => `${+(si(v) * 1e3).toPrecision(6)}`;
    const span = `${seg.from !== undefined ? mm(seg.from) : '0'}–` +
                 `${seg.to !== undefined ? mm(seg.to) + ' mm' : 'the end'}`;
    $('segment-name').textContent = `wait, ${span}`;
    $('segment-name').title = `the waiting time of the mold's segment from ${span}`;
    place('segment_wait', si(seg.cast.wait));
  }
  shown('pressure');
}

// A slider moved: the design takes its value in SI units, as a design file may hold it.
function toDesign(id) {
  const d = S.design, v = +$(id).value;
  d.cast = d.cast || {};
  if (id === 'radius') d.cast.radius = v / 1e3;
  if (id === 'ca') {
    d.cast.ca = v;
    delete d.cast.speed; delete d.cast.flow_rate; delete d.cast.film;
  }
  if (id === 'tau_w') d.cast.wait = v;
  if (id === 'segment_wait') d.mold.segments[segmentWithWait(d)].cast.wait = v;
  if (id === 'material') {
    const name = $('material').value;
    d.material = (name === S.designMaterialName) ? S.designMaterial : name;
  }
}

// ---- the views ---------------------------------------------------------------------------
let view = null;
// The 3D view, started with the page: three.js (2 MB of script) loads and runs, and its
// shaders compile, while the server computes the first answers.
let viewStarted = null;

function startView() {
  if (!viewStarted) {
    const t0 = performance.now();
    viewStarted = import('/studio/view3d.js').then(m => {
      const t1 = performance.now();
      view = new m.View3D($('view3d'));
      S.view3d = view;
      // the 3D view's start: three.js run, WebGL's context and the first (empty) frame [ms]
      S.viewStartMs = { import: t1 - t0, webgl: performance.now() - t1, at: t0 };
      return view;
    }).catch(e => {
      problem('webgl', `the 3D view could not start (it needs WebGL): ${e.message}`);
      return null;
    });
  }
  return viewStarted;
}

function pressureParam() {
  return `${$('pressure').value}kPa`;
}

function kappaAt() {
  const r = S.rod;
  if (!r || !r.kappa_n || !r.kappa_n.length) return NaN;
  return r.kappa_n[r.kappa_n.length - 1];
}

function redrawKappa() {
  if (S.bend) drawKappa($('kappa'), S.bend, +$('pressure').value * 1e3, kappaAt());
}

async function refreshCast(t0) {
  try {
    const r = await call('cast', 'cast', null, S.design);
    if (!r) return;
    problem('cast', null);
    S.cast = r.data;
    drawSection($('section'), S.cast);
    $('h-f').textContent = `${(S.cast.h_f * 1e6).toFixed(1)} µm`;
    $('speed').textContent = Number.isFinite(S.cast.speed)
      ? `${(S.cast.speed * 1e3).toFixed(2)} mm/s` : '–';
    if (S.design.cast && S.design.cast.ca === undefined && Number.isFinite(S.cast.ca)) {
      place('ca', S.cast.ca);
    }
    badges();
    S.lastSectionMs = performance.now() - t0;
    S.sectionUpdates++;
  } catch (e) {
    problem('cast', e.message);
  }
}

async function refreshBend(t0) {
  try {
    const r = await call('bend', 'bend', { model: 'scaling' }, S.design);
    if (!r) return;
    problem('bend', null);
    S.bend = r.data;
    redrawKappa();
    badges();
    S.lastBendMs = performance.now() - t0;
    S.bendUpdates++;
  } catch (e) {
    problem('bend', e.message);
  }
}

function nextFrame() {
  return new Promise(resolve => requestAnimationFrame(resolve));
}

function readouts(rod) {
  const last = rod.tip_angle.length - 1, a = rod.tip_angle[last];
  const out = $('tip-angle');
  out.dataset.rad = String(a);
  out.textContent = `${(a * 180 / Math.PI).toFixed(2)}°`;
  $('kappa-n').textContent = `${rod.kappa_n[last].toPrecision(4)} 1/m`;
  const tip = rod.tip[last];
  $('tip').textContent = '(' + tip.map(x => (x * 1e3).toFixed(1)).join(', ') + ') mm';
}

let rodSeq = 0;

async function refreshRod(t0) {
  stopPlayback();
  const seq = ++rodSeq;
  try {
    const tf = performance.now();
    const r = await call('rod', 'rod', { scenario: 'free', pressure: pressureParam(), shapes: 1 },
                         S.design);
    if (!r) return;
    const answered = performance.now();
    problem('rod', null);
    const rod = r.data;
    const note = $('view-note');
    if (!rod.shapes || !rod.shapes.length || !rod.rod) {
      // a network of branches: its rod JSON has each branch's tip, not the centerlines
      S.rod = rod;
      note.hidden = false;
      note.textContent = rod.network
        ? `This design is a network of ${rod.network.branches.length} branches: the 3D view ` +
          'draws a single rod. The branches\' tips at P (mm): ' +
          rod.network.branches.map((b, i) => `${i}: (` +
            b.tip[b.tip.length - 1].map(x => (x * 1e3).toFixed(1)).join(', ') + ')').join('; ')
        : 'The rod\'s answer holds no shape to draw.';
      const out = $('tip-angle');
      out.dataset.rad = '';
      out.textContent = '–';
      $('tip').textContent = '–';
      $('kappa-n').textContent = rod.kappa_n && rod.kappa_n.length
        ? `${rod.kappa_n[rod.kappa_n.length - 1].toPrecision(4)} 1/m` : '–';
      redrawKappa();
      badges();
      return;
    }
    note.hidden = true;
    if (!view && !(await startView())) return;
    await nextFrame();
    if (seq !== rodSeq) return;     // a newer request went out while this one waited
    const drawn = performance.now();
    view.setFrame(rod.rod.length, rod.rod.tube_radius);
    view.setShape(rod.shapes[rod.shapes.length - 1].centerline, rod.rod.tube_radius);
    view.render();
    const now = performance.now();
    // where the time went: the server's answer, the wait for a frame, the mesh and its render
    S.lastSplitMs = { request: answered - tf, frame: drawn - answered, render: now - drawn };
    S.rod = rod;
    S.lastRequest = r.url;
    S.lastRequestBody = r.body;
    readouts(rod);
    redrawKappa();
    badges();
    if (S.firstPaintMs === null) S.firstPaintMs = now;
    S.lastUpdateMs = now - t0;
    S.updates++;
    $('readouts').classList.remove('stale');
  } catch (e) {
    // the shape and the numbers shown are the last good design's: dimmed until the next
    problem('rod', e.message);
    $('readouts').classList.add('stale');
  }
}

// ---- motion playback ---------------------------------------------------------------------
const MOTION = { duration: 2, frames: 41 };
let playback = null;

function stopPlayback() {
  if (!playback) return;
  cancelAnimationFrame(playback.raf);
  playback = null;
  $('play').textContent = 'Play motion';
  $('play-time').textContent = `0 to P and back in ${MOTION.duration} s`;
  if (S.rod && view) {
    view.setShape(S.rod.shapes[S.rod.shapes.length - 1].centerline, S.rod.rod.tube_radius);
    view.render();
  }
}

async function play() {
  if (playback) { stopPlayback(); return; }
  if (!view) return;
  const kPa = +$('pressure').value > 0 ? $('pressure').value : '30';
  const button = $('play');
  button.disabled = true;
  button.textContent = 'computing…';
  try {
    const r = await call('rod', 'rod', {
      scenario: 'free', motion: `${MOTION.duration}s`, pressure: `0:${kPa}kPa:${MOTION.frames}`,
      program: 'sine', shapes: MOTION.frames }, S.design);
    if (!r) return;
    if (!r.data.shapes || !r.data.rod) {
      problem('motion', 'this design\'s motion has no centerlines to play (a network of ' +
                        'branches: the 3D view draws a single rod)');
      return;
    }
    problem('motion', null);
    const frames = r.data.shapes, R = r.data.rod.tube_radius, pressure = r.data.pressure;
    S.motion = r.data;
    const start = performance.now();
    playback = { raf: 0 };
    button.textContent = 'Stop';
    const step = () => {
      const t = (performance.now() - start) / 1e3;
      let k = 0;
      while (k + 1 < frames.length && frames[k + 1].time <= t) k++;
      view.setShape(frames[k].centerline, R);
      view.render();
      $('play-time').textContent =
        `t = ${frames[k].time.toFixed(2)} s, P = ${(pressure[k] / 1e3).toFixed(1)} kPa`;
      if (k + 1 >= frames.length) {
        playback.raf = 0;
        setTimeout(stopPlayback, 400);
        return;
      }
      playback.raf = requestAnimationFrame(step);
    };
    playback.raf = requestAnimationFrame(step);
  } catch (e) {
    problem('motion', e.message);
    button.textContent = 'Play motion';
  } finally {
    button.disabled = false;
    if (!playback) button.textContent = 'Play motion';
  }
}

// ---- start -------------------------------------------------------------------------------
function recipeChanged(id) {
  const t0 = performance.now();
  toDesign(id);
  if (id !== 'material') shown(id);
  refreshCast(t0);
  refreshBend(t0);
  refreshRod(t0);
  startView();
}

async function start() {
  let design, materials;
  try {
    [design, materials] = await Promise.all([call('design', 'design'),
                                             call('materials', 'materials')]);
  } catch (e) {
    problem('start', e.message);
    return;
  }
  S.design = design.data;
  S.designMaterial = S.design.material;
  S.designMaterialName = typeof S.design.material === 'string' ? S.design.material
    : S.design.material && (S.design.material.name || S.design.material.base);
  const sel = $('material');
  for (const m of materials.data) {
    const o = document.createElement('option');
    o.value = m.name;
    o.textContent = `${m.name} (G = ${(m.shear_modulus / 1e3).toFixed(0)} kPa)`;
    sel.appendChild(o);
  }
  $('design-name').textContent = S.design.description || '';
  fromDesign(S.design);
  for (const id of ['radius', 'ca', 'tau_w', 'segment_wait']) {
    $(id).addEventListener('input', () => recipeChanged(id));
  }
  sel.addEventListener('change', () => recipeChanged('material'));
  $('pressure').addEventListener('input', () => {
    const t0 = performance.now();
    shown('pressure');
    refreshRod(t0);
  });
  $('play').addEventListener('click', play);
  const t0 = performance.now();
  refreshCast(t0);
  refreshBend(t0);
  refreshRod(t0);
}

startView();
start();
