// The two flat views, drawn as SVG: the cured cross-section from the cast's profile h(psi),
// and the curvature kappa(P) from the bend's curve with the current pressure marked.
const NS = 'http://www.w3.org/2000/svg';

function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function text(parent, x, y, s, attrs) {
  const t = el('text', Object.assign({ x, y }, attrs || {}), parent);
  t.textContent = s;
  return t;
}

// A step of 1, 2 or 5 times a power of ten giving about n intervals up to max.
export function niceStep(max, n) {
  const raw = max / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function fmt(v, step) {
  const d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(d);
}

// The section: the outer circle of radius R (the tube's), and the void whose wall thickness
// is h(psi), psi measured from the top (the membrane, h_f) to the bottom (the bath), the
// section symmetric about the vertical. A scale bar in mm and the membrane's h_f in µm.
export function drawSection(box, cast) {
  const W = 320, H = 270, R = cast.radius;
  const s = 102 / R;                        // px per metre
  const cx = 112, cy = 138, tx = 224;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img',
                          'aria-label': 'cross-section', 'data-radius': String(R),
                          'data-h-f': String(cast.h_f) });
  el('circle', { cx, cy, r: R * s, class: 'solid' }, svg);
  const psi = cast.profile.psi, h = cast.profile.h;
  const right = [], left = [];
  for (let i = 0; i < psi.length; i++) {
    const r = (R - h[i]) * s;
    right.push([cx + r * Math.sin(psi[i]), cy - r * Math.cos(psi[i])]);
    left.push([cx - r * Math.sin(psi[i]), cy - r * Math.cos(psi[i])]);
  }
  const ring = right.concat(left.reverse());
  el('path', { class: 'void', d: 'M' + ring.map(p => p[0].toFixed(2) + ',' + p[1].toFixed(2))
                                      .join('L') + 'Z' }, svg);
  // the membrane at the top: two lines out to its thickness, h_f in µm
  const top = cy - R * s, inner = cy - (R - cast.h_f) * s;
  el('path', { class: 'dim', d: `M${cx},${top}H${tx - 4}M${cx},${inner}H${tx - 4}` }, svg);
  const label = text(svg, tx, top + 4, 'h', { 'font-size': 12, 'font-style': 'italic' });
  const sub = el('tspan', { 'baseline-shift': 'sub', 'font-size': 9 }, label);
  sub.textContent = 'f';
  const val = el('tspan', { 'font-style': 'normal' }, label);
  val.textContent = ` = ${(cast.h_f * 1e6).toFixed(0)} µm`;
  text(svg, tx, cy + 4, `R = ${(R * 1e3).toFixed(2)} mm`, { 'font-size': 12 });
  text(svg, tx, cy + 22, 'thickest wall', { 'font-size': 11, class: 'muted' });
  text(svg, tx, cy + 36, `${(cast.max_thickness * 1e3).toFixed(2)} mm`, { 'font-size': 12 });
  el('path', { class: 'dim', 'stroke-dasharray': '2 3', d: `M${cx},${cy}H${cx + R * s}` }, svg);
  // scale bar: a round length near R / 2
  const bar = niceStep(R * 1e3, 2) / 1e3;
  const x0 = W - 12 - bar * s, y0 = H - 10;
  el('path', { class: 'scale', d: `M${x0},${y0}H${x0 + bar * s}M${x0},${y0 - 4}V${y0 + 4}` +
                                  `M${x0 + bar * s},${y0 - 4}V${y0 + 4}` }, svg);
  text(svg, x0 + bar * s / 2, y0 - 7, `${+(bar * 1e3).toPrecision(3)} mm`,
       { 'font-size': 12, 'text-anchor': 'middle' });
  box.replaceChildren(svg);
  return svg;
}

// kappa against P: the curve of the scaling law in 1/m against kPa; the current pressure and
// the rod's natural curvature there as a dot.
export function drawKappa(box, bend, pressurePa, kappaAtP) {
  const W = 340, H = 250, m = { l: 50, r: 14, t: 14, b: 40 };
  const P = bend.pressure, k = (bend.scaling && bend.scaling.kappa) || [];
  const n = Math.min(P.length, k.length);
  const pmax = Math.max(P[n - 1] || 1, pressurePa) / 1e3;
  let kmax = 0;
  for (let i = 0; i < n; i++) if (Number.isFinite(k[i])) kmax = Math.max(kmax, k[i]);
  if (Number.isFinite(kappaAtP)) kmax = Math.max(kmax, kappaAtP);
  kmax = kmax > 0 ? kmax : 1;
  const xs = pmax > 0 ? (W - m.l - m.r) / pmax : 1, ys = (H - m.t - m.b) / kmax;
  const X = p => m.l + p * xs, Y = v => H - m.b - v * ys;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': 'kappa(P)' });
  const px = niceStep(pmax, 5), ky = niceStep(kmax, 4);
  for (let p = 0; p <= pmax + 1e-9; p += px) {
    el('path', { class: 'tick', d: `M${X(p)},${m.t}V${H - m.b}` }, svg);
    text(svg, X(p), H - m.b + 14, fmt(p, px), { 'font-size': 11, 'text-anchor': 'middle' });
  }
  for (let v = 0; v <= kmax + 1e-9; v += ky) {
    el('path', { class: 'tick', d: `M${m.l},${Y(v)}H${W - m.r}` }, svg);
    text(svg, m.l - 5, Y(v) + 4, fmt(v, ky), { 'font-size': 11, 'text-anchor': 'end' });
  }
  el('path', { class: 'axis', d: `M${m.l},${m.t}V${H - m.b}H${W - m.r}` }, svg);
  text(svg, (m.l + W - m.r) / 2, H - 6, 'pressure P (kPa)',
       { 'font-size': 12, 'text-anchor': 'middle' });
  text(svg, 13, (m.t + H - m.b) / 2, 'κ (1/m)',
       { 'font-size': 12, 'text-anchor': 'middle',
         transform: `rotate(-90 13 ${(m.t + H - m.b) / 2})` });
  const pts = [];
  for (let i = 0; i < n; i++) if (Number.isFinite(k[i])) pts.push(`${X(P[i] / 1e3)},${Y(k[i])}`);
  if (pts.length > 1) el('path', { class: 'curve', d: 'M' + pts.join('L') }, svg);
  if (Number.isFinite(kappaAtP)) {
    el('path', { class: 'dim', 'stroke-dasharray': '3 3',
                 d: `M${X(pressurePa / 1e3)},${H - m.b}V${Y(kappaAtP)}H${m.l}` }, svg);
    el('circle', { class: 'marker', cx: X(pressurePa / 1e3), cy: Y(kappaAtP), r: 5 }, svg);
    const right = X(pressurePa / 1e3) < W / 2;
    text(svg, X(pressurePa / 1e3) + (right ? 8 : -8), Y(kappaAtP) - 8,
         `${(pressurePa / 1e3).toFixed(1)} kPa, ${kappaAtP.toPrecision(3)} 1/m`,
         { 'font-size': 11, 'text-anchor': right ? 'start' : 'end' });
  }
  box.replaceChildren(svg);
  return svg;
}
