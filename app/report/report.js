// bipedgen report: draws the run's figures with Chart.js and animates the
// robot from the embedded data (window data block "bipedgen-data"). The
// figures are specified by bipedgen (app/report/report_data.cc): each dataset
// names the CSV columns it plots and the unit conversion (and, with "mask", a
// column whose zero rows are left out), so every number on the page is one of
// the run's own. window.bipedgenReport hands the player, the charts and the
// views to a script that drives the page (the browser test's self-test,
// tests/report/report_selftest.js).
(function () {
  'use strict';

  const ERRORS = window.__bipedgenErrors || [];
  const WARNINGS = window.__bipedgenWarnings || [];

  let D;
  try {
    D = JSON.parse(document.getElementById('bipedgen-data').textContent);
    if (typeof Chart === 'undefined') throw new Error('Chart.js is missing from the page');
  } catch (e) {
    ERRORS.push('setup: ' + e);
    window.bipedgenReport = { failed: 'setup', errors: ERRORS, warnings: WARNINGS };
    return;
  }

  const TABLES = {};
  for (const name of Object.keys(D.tables)) TABLES[name] = D.tables[name].columns;
  const RUN = TABLES.run;
  const T = RUN.t_s;
  const N = T.length;
  const T0 = T[0];
  const T1 = T[N - 1];
  const LEGS = ['L', 'R'];
  const LEG_COLOR = ['#1f5fbf', '#d0312d'];
  const CG_COLOR = '#2ca02c';
  const ZMP_COLOR = '#c0399b';
  const POLY_COLOR = 'rgba(60, 179, 113, 0.28)';
  const POLY_EDGE = '#2e8b57';
  const ZMP_FORM = D.meta.zmp_form === 'eq6' ? 'O_ZMP6' : 'O_ZMP5';

  // ---------------------------------------------------------------- helpers
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    if (attrs) for (const k of Object.keys(attrs)) {
      if (k === 'text') e.textContent = attrs[k];
      else if (k === 'class') e.className = attrs[k];
      else e.setAttribute(k, attrs[k]);
    }
    if (children) for (const c of children) e.appendChild(c);
    return e;
  }
  function col(table, name) {
    const t = TABLES[table];
    if (!t) throw new Error('no table ' + table);
    const c = t[name];
    if (!c) throw new Error('table ' + table + ' has no column ' + name);
    return c;
  }
  // The sample interval holding t in a table's time column: {i, a}, value = c[i] + a (c[i+1] - c[i]).
  function locate(times, t) {
    const n = times.length;
    if (!(t > times[0])) return { i: 0, a: 0 };
    if (t >= times[n - 1]) return { i: n - 1, a: 0 };
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return { i: lo, a: (t - times[lo]) / (times[lo + 1] - times[lo]) };
  }
  function value(c, at) {
    return at.i + 1 < c.length ? c[at.i] + at.a * (c[at.i + 1] - c[at.i]) : c[at.i];
  }
  function nearest(at) { return at.a < 0.5 ? at.i : Math.min(at.i + 1, N - 1); }
  function fmt(x, digits) { return Number(x).toFixed(digits); }

  // ---------------------------------------------------------------- header, summary, notes
  document.getElementById('origin').textContent = D.meta.origin + ' · ' + D.meta.generator;
  const summary = document.getElementById('summary');
  summary.appendChild(el('caption', { text: 'Summary (analysis.json)' }));
  for (const [k, v] of D.summary_rows) summary.appendChild(el('tr', null, [el('td', { text: k }), el('td', { text: v })]));
  const notes = document.getElementById('notes');
  for (const n of D.notes) notes.appendChild(el('li', { text: n }));
  const solver = document.getElementById('solver');
  if (D.solver_rows) {
    solver.appendChild(el('caption', { text: 'Optimizer (solver.json)' }));
    for (const [k, v] of D.solver_rows) solver.appendChild(el('tr', null, [el('td', { text: k }), el('td', { text: v })]));
  }
  document.getElementById('footer').textContent =
    'Written by ' + D.meta.generator + '. Plots: Chart.js (Debian libjs-chart.js)' +
    (typeof THREE !== 'undefined' ? '; 3D view: three.js r' + THREE.REVISION + ' (Debian libjs-three)' : '') +
    '. Data: ' + D.tables.run.source + (D.tables.unbalanced ? ', ' + D.tables.unbalanced.source : '') +
    (D.tables.sim ? ', ' + D.tables.sim.source : '') + '.';

  // ---------------------------------------------------------------- player state
  const player = { t: T0, playing: false, speed: 1, last: null, frames: 0, timer: null };
  const listeners = [];
  function setTime(t) {
    if (!isFinite(t)) return;
    player.t = Math.min(Math.max(t, T0), T1);
    for (const f of listeners) f(player.t);
  }

  // ---------------------------------------------------------------- figures
  const charts = [];  // {spec, chart, overlay}

  // Chart.js plugin: shade the double-support windows behind the data (and,
  // for a simulated walk that fell, the time after the fall), and keep the
  // time cursor overlay in step with every re-render (resize, legend).
  Chart.register({
    id: 'bipedgenDecor',
    beforeDatasetsDraw(chart) {
      const st = chart.$bipedgen;
      if (!st) return;
      const { ctx, chartArea: a, scales } = chart;
      ctx.save();
      if (st.spec.shade && D.double_support[st.spec.shade]) {
        ctx.fillStyle = 'rgba(0, 0, 0, 0.06)';
        for (const [lo, hi] of D.double_support[st.spec.shade]) {
          const x0 = Math.max(a.left, scales.x.getPixelForValue(lo));
          const x1 = Math.min(a.right, scales.x.getPixelForValue(hi));
          if (x1 > x0) ctx.fillRect(x0, a.top, x1 - x0, a.bottom - a.top);
        }
      }
      if (typeof st.spec.fall_s === 'number') {
        const x = scales.x.getPixelForValue(st.spec.fall_s);
        if (x < a.right) {
          ctx.fillStyle = 'rgba(208, 49, 45, 0.07)';
          ctx.fillRect(Math.max(a.left, x), a.top, a.right - Math.max(a.left, x), a.bottom - a.top);
        }
        if (x >= a.left && x <= a.right) {
          ctx.strokeStyle = '#d0312d';
          ctx.lineWidth = 1.5;
          ctx.setLineDash([5, 3]);
          ctx.beginPath();
          ctx.moveTo(x, a.top);
          ctx.lineTo(x, a.bottom);
          ctx.stroke();
          ctx.setLineDash([]);
          ctx.fillStyle = '#d0312d';
          ctx.font = '11px sans-serif';
          ctx.fillText('falls', Math.min(x + 4, a.right - 30), a.top + 12);
        }
      }
      ctx.restore();
    },
    afterRender(chart) { if (chart.$bipedgen) drawCursor(chart.$bipedgen); },
  });

  function dataset(spec) {
    let data;
    if (spec.points) {
      data = spec.points.map(p => (p === null ? { x: null, y: null } : { x: p[0], y: p[1] }));
    } else {
      const xs = col(spec.table, spec.x), ys = col(spec.table, spec.y);
      const mask = spec.mask ? col(spec.table, spec.mask) : null;
      // A masked row stays as a gap, so point i is still row i of the table.
      data = new Array(xs.length);
      for (let i = 0; i < xs.length; ++i)
        data[i] = mask && !mask[i] ? { x: null, y: null } : { x: spec.sx * xs[i], y: spec.oy + spec.sy * ys[i] };
    }
    return {
      label: spec.label,
      data: data,
      borderColor: spec.color,
      backgroundColor: spec.color,
      borderWidth: spec.width || 1.5,
      borderDash: spec.dash ? [6, 4] : [],
      pointRadius: 0,
      pointHitRadius: 3,
      stepped: spec.stepped ? 'middle' : false,
      fill: false,
      tension: 0,
      spanGaps: false,
      yAxisID: spec.axis === 'y2' ? 'y2' : 'y',
      bipedgen: spec,
    };
  }

  function drawCursor(st) {
    const chart = st.chart, ov = st.overlay;
    const w = chart.width, h = chart.height, r = window.devicePixelRatio || 1;
    if (ov.width !== Math.round(w * r) || ov.height !== Math.round(h * r)) {
      ov.width = Math.round(w * r);
      ov.height = Math.round(h * r);
      ov.style.width = w + 'px';
      ov.style.height = h + 'px';
    }
    const g = ov.getContext('2d');
    g.setTransform(r, 0, 0, r, 0, 0);
    g.clearRect(0, 0, w, h);
    const a = chart.chartArea;
    if (!a || st.spec.kind === 'iterations') return;
    if (st.spec.kind === 'time') {
      const x = chart.scales.x.getPixelForValue(player.t);
      if (x < a.left - 0.5 || x > a.right + 0.5) return;
      g.strokeStyle = 'rgba(20, 20, 20, 0.75)';
      g.lineWidth = 1;
      g.beginPath();
      g.moveTo(x, a.top);
      g.lineTo(x, a.bottom);
      g.stroke();
      return;
    }
    for (const m of st.spec.markers) {
      const times = col(m.table, 't_s');
      // No marker past the end of a table that ends early (a simulation that fell).
      if (player.t > times[times.length - 1] + 1e-9) continue;
      const at = locate(times, player.t);
      if (m.mask && !col(m.table, m.mask)[at.a < 0.5 ? at.i : Math.min(at.i + 1, times.length - 1)]) continue;
      const px = chart.scales.x.getPixelForValue(m.sx * value(col(m.table, m.x), at));
      const py = chart.scales.y.getPixelForValue(m.oy + m.sy * value(col(m.table, m.y), at));
      if (!isFinite(px) || !isFinite(py)) continue;
      g.fillStyle = m.color;
      g.strokeStyle = '#fff';
      g.lineWidth = 1.5;
      g.beginPath();
      g.arc(px, py, 5, 0, 2 * Math.PI);
      g.fill();
      g.stroke();
    }
  }

  // Equal units on both axes (paths and the top view): widen the shorter range.
  function fitAspect(st) {
    const chart = st.chart, a = chart.chartArea;
    if (!a) return;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const ds of chart.data.datasets)
      for (const p of ds.data) {
        if (p.x === null || p.y === null) continue;
        x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x);
        y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y);
      }
    if (!(x1 > x0) || !(y1 > y0)) return;
    const pad = 0.06;
    let xr = (x1 - x0) * (1 + 2 * pad), yr = (y1 - y0) * (1 + 2 * pad);
    const w = a.right - a.left, h = a.bottom - a.top;
    if (xr / w > yr / h) yr = xr * h / w; else xr = yr * w / h;
    const xc = (x0 + x1) / 2, yc = (y0 + y1) / 2;
    const sx = chart.options.scales.x, sy = chart.options.scales.y;
    const nx0 = xc - xr / 2, nx1 = xc + xr / 2, ny0 = yc - yr / 2, ny1 = yc + yr / 2;
    if (Math.abs((sx.min || 0) - nx0) < 1e-9 * xr && Math.abs((sy.min || 0) - ny0) < 1e-9 * yr) return;
    sx.min = nx0; sx.max = nx1; sy.min = ny0; sy.max = ny1;
    chart.update('none');
  }

  const TOC = document.getElementById('toc');
  TOC.appendChild(el('a', { href: '#summary-section', text: 'Run' }));
  TOC.appendChild(el('a', { href: '#animation-section', text: 'Animation' }));
  const figuresRoot = document.getElementById('figures');
  const groups = {};
  function group(name) {
    if (groups[name]) return groups[name];
    const id = 'group-' + name.toLowerCase().replace(/[^a-z0-9]+/g, '-');
    const sec = el('section', { class: 'group', id: id }, [el('h2', { text: name })]);
    const grid = el('div', { class: 'grid' });
    sec.appendChild(grid);
    figuresRoot.appendChild(sec);
    TOC.appendChild(el('a', { href: '#' + id, text: name }));
    return (groups[name] = grid);
  }

  function figure(spec) {
    const canvas = el('canvas', { id: 'chart-' + spec.id, class: 'chart', role: 'img', 'aria-label': spec.title });
    const overlay = el('canvas', { class: 'overlay' });
    const plot = el('div', { class: 'plot' }, [canvas, overlay]);
    const card = el('div', { class: 'card' + (spec.id === 'top' ? ' wide' : ''), id: 'figure-' + spec.id }, [plot]);
    if (spec.caption) card.appendChild(el('p', { class: 'caption', text: spec.caption }));
    group(spec.group).appendChild(card);
    const datasets = spec.datasets.map(dataset);
    const time = spec.kind === 'time';
    const scales = {
      x: { type: 'linear', title: { display: true, text: spec.x_label } },
      y: { type: 'linear', position: 'left', title: { display: true, text: spec.y_label } },
    };
    if (time) {
      scales.x.min = T0;
      scales.x.max = typeof spec.x_max === 'number' ? spec.x_max : T1;
      scales.x.ticks = { includeBounds: false };
    }
    if (spec.equal_aspect) { scales.x.ticks = { includeBounds: false }; scales.y.ticks = { includeBounds: false }; }
    if (spec.id === 'fig6') { scales.y.min = -0.1; scales.y.max = 1.1; scales.y.ticks = { stepSize: 1, includeBounds: false }; }
    if (spec.y2_label) scales.y2 = { type: 'linear', position: 'right', grid: { drawOnChartArea: false }, title: { display: true, text: spec.y2_label } };
    if (spec.kind === 'iterations') scales.x.ticks = { precision: 0 };
    const st = { spec: spec, overlay: overlay, chart: null };
    st.chart = new Chart(canvas.getContext('2d'), {
      type: 'line',
      data: { datasets: datasets },
      options: {
        animation: false,
        responsive: true,
        maintainAspectRatio: false,
        normalized: true,
        interaction: time ? { mode: 'nearest', axis: 'x', intersect: false } : { mode: 'nearest', intersect: true },
        scales: scales,
        plugins: {
          title: { display: true, text: spec.title, font: { size: 14 } },
          legend: { position: 'bottom', labels: { boxWidth: 18, boxHeight: 2, font: { size: 11 } } },
          tooltip: { enabled: true },
        },
        onClick(evt, _els, chart) { if (time) setTime(chart.scales.x.getValueForPixel(evt.x)); },
        onResize() { if (spec.equal_aspect) setTimeout(() => fitAspect(st), 0); },
      },
    });
    st.chart.$bipedgen = st;
    st.chart.draw();  // again, now with the shading and the cursor (the first render came before $bipedgen)
    if (spec.equal_aspect) fitAspect(st);
    charts.push(st);
    return st;
  }

  // The simulation's verdict leads its group: the groups are laid out in the
  // figures' order first, so the card can go in before the group's figures.
  if (D.sim) {
    for (const spec of D.figures) group(spec.group);
    const table = el('table', { class: 'kv' });
    for (const [k, v] of D.sim.rows) table.appendChild(el('tr', null, [el('td', { text: k }), el('td', { text: v })]));
    group(D.sim.group).appendChild(el('div', { class: 'card wide verdict-card', id: 'sim-verdict' }, [
      el('h3', { class: 'verdict ' + D.sim.verdict, text: D.sim.headline }),
      el('p', { class: 'caption', text: D.sim.title }),
      table]));
  }
  for (const spec of D.figures) figure(spec);
  if (!D.meta.has_history) {
    const text = D.meta.has_solver
      ? 'Optimizer progress: solver.json has no per-iteration history, so there is nothing to plot; its result is in the table at the top.'
      : 'Optimizer progress: this run has no solver.json (not an optimize run, or --from a folder without it).';
    group('Optimizer').appendChild(el('div', { class: 'card note-card', id: 'figure-optimizer-note', text: text }));
  }
  listeners.push(() => { for (const st of charts) drawCursor(st); });

  // ---------------------------------------------------------------- the robot at time t
  function rotation(q) {  // Rz(th1) Rx(th2) Ry(th3 + th4 + th5) Rx(th6), row-major 3x3
    const mul = (A, B) => {
      const C = new Array(9).fill(0);
      for (let r = 0; r < 3; ++r) for (let c = 0; c < 3; ++c) for (let k = 0; k < 3; ++k) C[3 * r + c] += A[3 * r + k] * B[3 * k + c];
      return C;
    };
    const Rz = a => [Math.cos(a), -Math.sin(a), 0, Math.sin(a), Math.cos(a), 0, 0, 0, 1];
    const Rx = a => [1, 0, 0, 0, Math.cos(a), -Math.sin(a), 0, Math.sin(a), Math.cos(a)];
    const Ry = a => [Math.cos(a), 0, Math.sin(a), 0, 1, 0, -Math.sin(a), 0, Math.cos(a)];
    return mul(mul(mul(Rz(q[0]), Rx(q[1])), Ry(q[2] + q[3] + q[4])), Rx(q[5]));
  }
  function point(prefix, at, base) {
    const p = [value(col('run', prefix + '_x_m'), at), value(col('run', prefix + '_y_m'), at), value(col('run', prefix + '_z_m'), at)];
    return base ? [p[0] + base[0], p[1] + base[1], p[2] + base[2]] : p;
  }
  function sole(leg, S, q) {
    const f = D.robot.foot[leg], R = rotation(q), a = f.length_m / 2, b = f.width_m / 2;
    return [[a, b], [-a, b], [-a, -b], [a, -b]].map(([u, v]) => [
      S[0] + R[0] * u + R[1] * v, S[1] + R[3] * u + R[4] * v, S[2] + R[6] * u + R[7] * v]);
  }
  function hull(points) {  // convex hull in the x-y plane (monotone chain)
    const p = points.map(v => [v[0], v[1]]).sort((u, v) => u[0] - v[0] || u[1] - v[1]);
    if (p.length < 3) return p;
    const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    const lower = [], upper = [];
    for (const v of p) { while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], v) <= 0) lower.pop(); lower.push(v); }
    for (let i = p.length - 1; i >= 0; --i) { const v = p[i]; while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], v) <= 0) upper.pop(); upper.push(v); }
    return lower.slice(0, -1).concat(upper.slice(0, -1));
  }
  function pose(t) {
    const at = locate(T, t), k = nearest(at);
    const O_R = point('O_R', at);
    const legs = [0, 1].map(j => {
      const L = LEGS[j];
      const chain = [];
      for (let p = 1; p <= 6; ++p) chain.push(point('R_J' + p + '_' + L, at, O_R));
      const S = point('R_S_' + L, at, O_R);
      chain.push(S);
      const q = [1, 2, 3, 4, 5, 6].map(n => value(col('run', 'th' + L + n + '_rad'), at));
      return { chain: chain, S: S, sole: sole(j, S, q), contact: col('run', 'contact_' + L)[k] > 0.5 };
    });
    const standing = legs.filter(l => l.contact);
    const support = hull([].concat(...(standing.length ? standing : [legs[col('run', 'support_leg_0L_1R')[k] > 0.5 ? 1 : 0]]).map(l => l.sole)));
    return {
      t: t, k: k, O_R: O_R, legs: legs, support: support,
      cg: point('O_CG', at), zmp: point(ZMP_FORM, at),
      double: col('run', 'double_support')[k] > 0.5, supportLeg: col('run', 'support_leg_0L_1R')[k] > 0.5 ? 1 : 0,
    };
  }

  // ---------------------------------------------------------------- 2-D views
  const ground = 0.0;  // O's ground plane z = 0
  const extent = (() => {
    const e = { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity, z1: 0 };
    for (const h of D.footholds) { e.x0 = Math.min(e.x0, h.x_m); e.x1 = Math.max(e.x1, h.x_m); e.y0 = Math.min(e.y0, h.y_m); e.y1 = Math.max(e.y1, h.y_m); }
    for (const c of ['O_R', 'O_F_L', 'O_F_R']) {
      const xs = col('run', c + '_x_m'), ys = col('run', c + '_y_m'), zs = col('run', c + '_z_m');
      for (let i = 0; i < N; ++i) { e.x0 = Math.min(e.x0, xs[i]); e.x1 = Math.max(e.x1, xs[i]); e.y0 = Math.min(e.y0, ys[i]); e.y1 = Math.max(e.y1, ys[i]); e.z1 = Math.max(e.z1, zs[i]); }
    }
    const foot = Math.max(D.robot.foot[0].length_m, D.robot.foot[1].length_m);
    e.x0 -= foot; e.x1 += foot; e.y0 -= foot; e.y1 += foot; e.z1 += 0.08;  // room for the trunk
    return e;
  })();
  // A view maps O to the canvas: u, v are the world coordinates across and up the screen.
  const VIEWS = [
    { id: 'view-front', uv: p => [p[1], p[2]], u: [extent.y0, extent.y1], v: [ground - 0.03, extent.z1], depth: p => p[0] },
    { id: 'view-side', uv: p => [p[0], p[2]], u: [extent.x0, extent.x1], v: [ground - 0.03, extent.z1], depth: p => -p[1] },
    { id: 'view-top', uv: p => [p[0], p[1]], u: [extent.x0, extent.x1], v: [extent.y0, extent.y1], depth: p => p[2], top: true },
  ].map(v => Object.assign(v, { canvas: document.getElementById(v.id) }));

  function prepare(view) {
    const c = view.canvas, r = window.devicePixelRatio || 1;
    const w = c.clientWidth || 400, h = c.clientHeight || 300;
    if (c.width !== Math.round(w * r) || c.height !== Math.round(h * r)) { c.width = Math.round(w * r); c.height = Math.round(h * r); }
    const g = c.getContext('2d');
    g.setTransform(r, 0, 0, r, 0, 0);
    const du = view.u[1] - view.u[0], dv = view.v[1] - view.v[0];
    const s = Math.min((w - 20) / du, (h - 30) / dv);
    const cu = (view.u[0] + view.u[1]) / 2, cv = (view.v[0] + view.v[1]) / 2;
    view.px = p => { const [u, v] = view.uv(p); return [w / 2 + s * (u - cu), h / 2 + 6 - s * (v - cv)]; };
    view.scale = s; view.w = w; view.h = h;
    return g;
  }
  function path(g, pts, close) {
    g.beginPath();
    pts.forEach((p, i) => (i ? g.lineTo(p[0], p[1]) : g.moveTo(p[0], p[1])));
    if (close) g.closePath();
  }
  function scaleBar(g, view) {
    const len = 0.1 * view.scale;
    g.strokeStyle = '#555'; g.fillStyle = '#555'; g.lineWidth = 1.5;
    path(g, [[10, view.h - 10], [10 + len, view.h - 10]]); g.stroke();
    g.font = '11px sans-serif'; g.fillText('0.1 m', 14 + len, view.h - 6);
  }
  function drawView(view, P) {
    const g = prepare(view);
    g.clearRect(0, 0, view.w, view.h);
    g.fillStyle = '#fbfbfb'; g.fillRect(0, 0, view.w, view.h);
    const px = view.px;
    if (!view.top) {  // the ground line with ticks every 0.1 m
      const a = px([extent.x0 - 1, extent.y0 - 1, ground]), b = px([extent.x1 + 1, extent.y1 + 1, ground]);
      g.strokeStyle = '#999'; g.lineWidth = 1; path(g, [[0, a[1]], [view.w, a[1]]]); g.stroke();
      g.fillStyle = '#e9e6df'; g.fillRect(0, a[1], view.w, view.h - a[1]);
      void b;
    } else {
      g.strokeStyle = '#eee'; g.lineWidth = 1;
      for (let x = Math.ceil(extent.x0 * 10) / 10; x <= extent.x1; x += 0.1) { const p = px([x, 0, 0]); path(g, [[p[0], 0], [p[0], view.h]]); g.stroke(); }
      for (let y = Math.ceil(extent.y0 * 10) / 10; y <= extent.y1; y += 0.1) { const p = px([0, y, 0]); path(g, [[0, p[1]], [view.w, p[1]]]); g.stroke(); }
      // all footholds, the ZMP path walked so far
      for (const h of D.footholds) {
        const f = D.robot.foot[h.leg], a = f.length_m / 2, b = f.width_m / 2, c = Math.cos(h.yaw_rad), s = Math.sin(h.yaw_rad);
        const pts = [[a, b], [-a, b], [-a, -b], [a, -b]].map(([u, v]) => px([h.x_m + c * u - s * v, h.y_m + s * u + c * v, 0]));
        g.strokeStyle = LEG_COLOR[h.leg]; g.globalAlpha = 0.35; g.lineWidth = 1; path(g, pts, true); g.stroke(); g.globalAlpha = 1;
      }
      const zx = col('run', ZMP_FORM + '_x_m'), zy = col('run', ZMP_FORM + '_y_m');
      const trail = [];
      for (let i = 0; i < N && T[i] <= P.t; ++i) trail.push(px([zx[i], zy[i], 0]));
      trail.push(px(P.zmp));
      g.strokeStyle = ZMP_COLOR; g.globalAlpha = 0.6; g.lineWidth = 1.2; path(g, trail); g.stroke(); g.globalAlpha = 1;
    }
    // support polygon: filled in the top view, its extent on the ground in the side views
    const poly = P.support.map(p => px([p[0], p[1], ground]));
    if (view.top) {
      g.fillStyle = POLY_COLOR; g.strokeStyle = POLY_EDGE; g.lineWidth = 1.5; path(g, poly, true); g.fill(); g.stroke();
    } else {
      const us = poly.map(p => p[0]);
      const y = px([0, 0, ground])[1];
      g.fillStyle = POLY_COLOR; g.fillRect(Math.min(...us), y - 3, Math.max(...us) - Math.min(...us), 6);
      g.strokeStyle = POLY_EDGE; g.lineWidth = 1; g.strokeRect(Math.min(...us), y - 3, Math.max(...us) - Math.min(...us), 6);
    }
    // legs, far one first
    const order = [0, 1].sort((a, b) => view.depth(P.legs[a].S) - view.depth(P.legs[b].S));
    if (view.top) order.reverse();
    const drawLeg = j => {
      const L = P.legs[j];
      g.fillStyle = LEG_COLOR[j]; g.globalAlpha = L.contact ? 0.45 : 0.2;
      path(g, L.sole.map(px), true); g.fill(); g.globalAlpha = 1;
      g.strokeStyle = LEG_COLOR[j]; g.lineWidth = 1.5; path(g, L.sole.map(px), true); g.stroke();
      g.lineWidth = 4; g.lineCap = 'round'; g.lineJoin = 'round';
      path(g, L.chain.map(px)); g.stroke();
      g.fillStyle = '#fff'; g.strokeStyle = LEG_COLOR[j]; g.lineWidth = 1.5;
      for (const p of L.chain.slice(0, 6)) { const q = px(p); g.beginPath(); g.arc(q[0], q[1], 3, 0, 2 * Math.PI); g.fill(); g.stroke(); }
    };
    const body = () => {
      // the trunk, drawn schematically: a box from the hip joints up past R
      const hipL = P.legs[0].chain[0], hipR = P.legs[1].chain[0], R = P.O_R;
      const corners = [];
      for (const dx of [-0.03, 0.03]) for (const y of [hipL[1] + 0.008, hipR[1] - 0.008]) for (const z of [Math.min(hipL[2], hipR[2]), R[2] + 0.05]) corners.push(px([R[0] + dx, y, z]));
      const us = corners.map(p => p[0]), vs = corners.map(p => p[1]);
      g.fillStyle = 'rgba(120, 120, 130, 0.35)'; g.strokeStyle = '#555'; g.lineWidth = 1.2;
      g.fillRect(Math.min(...us), Math.min(...vs), Math.max(...us) - Math.min(...us), Math.max(...vs) - Math.min(...vs));
      g.strokeRect(Math.min(...us), Math.min(...vs), Math.max(...us) - Math.min(...us), Math.max(...vs) - Math.min(...vs));
      g.strokeStyle = '#333'; g.lineWidth = 3; path(g, [px(hipL), px(R), px(hipR)]); g.stroke();
      const r = px(R); g.fillStyle = '#333'; g.beginPath(); g.arc(r[0], r[1], 3.5, 0, 2 * Math.PI); g.fill();
    };
    if (view.top) { drawLeg(order[0]); drawLeg(order[1]); body(); }
    else { drawLeg(order[0]); body(); drawLeg(order[1]); }
    // CG (with its projection to the ground) and ZMP
    const cg = px(P.cg), cgg = px([P.cg[0], P.cg[1], ground]), z = px([P.zmp[0], P.zmp[1], ground]);
    if (!view.top) { g.strokeStyle = CG_COLOR; g.setLineDash([3, 3]); g.lineWidth = 1; path(g, [cg, cgg]); g.stroke(); g.setLineDash([]); }
    g.fillStyle = CG_COLOR; g.strokeStyle = '#fff'; g.lineWidth = 1.5; g.beginPath(); g.arc(cg[0], cg[1], 5.5, 0, 2 * Math.PI); g.fill(); g.stroke();
    g.strokeStyle = ZMP_COLOR; g.lineWidth = 3; path(g, [[z[0] - 7, z[1]], [z[0] + 7, z[1]]]); g.stroke(); path(g, [[z[0], z[1] - 7], [z[0], z[1] + 7]]); g.stroke();
    scaleBar(g, view);
  }

  // ---------------------------------------------------------------- 3-D view (three.js, optional)
  const view3d = (() => {
    const host = document.getElementById('view-3d');
    const caption = document.getElementById('view-3d-caption');
    const say = text => { host.appendChild(el('div', { class: 'nogl', text: text })); caption.textContent = '3D view: not shown'; return null; };
    if (typeof THREE === 'undefined') return say('The 3D view is not included in this page (written with --no-3d, or without libjs-three).');
    // Probe for WebGL first: three.js reports a failed context as a console error.
    const canvas = document.createElement('canvas');
    let gl = null;
    try { gl = canvas.getContext('webgl', { antialias: true }) || canvas.getContext('experimental-webgl', { antialias: true }); } catch (e) { gl = null; }
    if (!gl) return say('The 3D view needs WebGL, which this browser does not provide here. The three 2-D views show the same motion.');
    const w = host.clientWidth || 400, h = host.clientHeight || 300;
    const renderer = new THREE.WebGLRenderer({ canvas: canvas, context: gl, antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(w, h);
    renderer.setClearColor(0xfbfbfb);
    host.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(35, w / h, 0.01, 50);
    camera.up.set(0, 0, 1);
    const cx = (extent.x0 + extent.x1) / 2, cy = (extent.y0 + extent.y1) / 2;
    camera.position.set(cx + 0.55, cy - 0.85, 0.55);
    const target = new THREE.Vector3(cx, cy, 0.12);
    camera.lookAt(target);
    let controls = null;
    if (THREE.OrbitControls) { controls = new THREE.OrbitControls(camera, renderer.domElement); controls.target.copy(target); controls.update(); }
    scene.add(new THREE.AmbientLight(0xffffff, 0.7));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6); sun.position.set(1, -1, 2); scene.add(sun);
    const grid = new THREE.GridHelper(Math.max(1, Math.ceil((extent.x1 - extent.x0) * 2) / 2 + 0.5), 20, 0xbbbbbb, 0xdddddd);
    grid.rotation.x = Math.PI / 2; grid.position.set(cx, cy, 0); scene.add(grid);
    const lineOf = (n, color, width) => {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
      const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: color, linewidth: width || 1 }));
      line.frustumCulled = false; scene.add(line); return line;
    };
    const setLine = (line, pts, close) => {
      const a = line.geometry.attributes.position;
      const all = close ? pts.concat([pts[0]]) : pts;
      for (let i = 0; i < all.length && i < a.count; ++i) a.setXYZ(i, all[i][0], all[i][1], all[i][2]);
      line.geometry.setDrawRange(0, Math.min(all.length, a.count)); a.needsUpdate = true;
    };
    for (const hd of D.footholds) {
      const f = D.robot.foot[hd.leg], a = f.length_m / 2, b = f.width_m / 2, c = Math.cos(hd.yaw_rad), s = Math.sin(hd.yaw_rad);
      const pts = [[a, b], [-a, b], [-a, -b], [a, -b]].map(([u, v]) => [hd.x_m + c * u - s * v, hd.y_m + s * u + c * v, 0.0005]);
      setLine(lineOf(5, hd.leg ? 0xe8a0a0 : 0xa0b8e8), pts, true);
    }
    const legs = [0, 1].map(j => lineOf(7, LEG_COLOR[j]));
    const soles = [0, 1].map(j => lineOf(5, LEG_COLOR[j]));
    const hip = lineOf(3, 0x333333);
    const poly = lineOf(17, POLY_EDGE);
    const ball = (r, color) => { const m = new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), new THREE.MeshLambertMaterial({ color: color })); scene.add(m); return m; };
    const joints = [];
    for (let j = 0; j < 2; ++j) for (let p = 0; p < 6; ++p) joints.push(ball(0.006, LEG_COLOR[j]));
    const cg = ball(0.012, CG_COLOR), zmp = ball(0.008, ZMP_COLOR);
    const trunk = new THREE.Mesh(new THREE.BoxGeometry(0.06, 1, 1), new THREE.MeshLambertMaterial({ color: 0x9a9aa6, transparent: true, opacity: 0.6 }));
    scene.add(trunk);
    const update = P => {
      for (let j = 0; j < 2; ++j) {
        setLine(legs[j], P.legs[j].chain);
        setLine(soles[j], P.legs[j].sole, true);
        for (let p = 0; p < 6; ++p) joints[6 * j + p].position.set(...P.legs[j].chain[p]);
      }
      const hL = P.legs[0].chain[0], hR = P.legs[1].chain[0];
      setLine(hip, [hL, P.O_R, hR]);
      trunk.scale.set(1, hL[1] - hR[1] + 0.016, P.O_R[2] + 0.05 - Math.min(hL[2], hR[2]));
      trunk.position.set(P.O_R[0], (hL[1] + hR[1]) / 2, (P.O_R[2] + 0.05 + Math.min(hL[2], hR[2])) / 2);
      setLine(poly, P.support.map(p => [p[0], p[1], 0.001]), true);
      cg.position.set(...P.cg);
      zmp.position.set(P.zmp[0], P.zmp[1], 0.002);
      renderer.render(scene, camera);
    };
    if (controls) controls.addEventListener('change', () => renderer.render(scene, camera));
    return { update: update, canvas: renderer.domElement };
  })();

  function drawAll(t) {
    const P = pose(t);
    for (const v of VIEWS) drawView(v, P);
    if (view3d) view3d.update(P);
    clock.textContent = 't = ' + fmt(t, 3) + ' s (sample ' + (P.k + 1) + ' of ' + N + ') · ' +
      (P.double ? 'double support' : 'single support on ' + LEGS[P.supportLeg]) + ' · margin ' +
      fmt(1000 * col('run', 'margin_m')[P.k], 1) + ' mm';
    scrub.value = String(Math.round(1000 * (t - T0) / (T1 - T0)));
  }

  // ---------------------------------------------------------------- controls
  const playButton = document.getElementById('play');
  const speed = document.getElementById('speed');
  const scrub = document.getElementById('scrub');
  const clock = document.getElementById('clock');
  listeners.push(drawAll);
  // The clock is performance.now(), the frames come from a timer rather than
  // requestAnimationFrame: headless browsers running on virtual time (the
  // self-test) advance timers and performance.now() together, but not always
  // animation frames.
  function frame() {
    player.timer = null;
    if (!player.playing) return;
    const now = window.performance.now();
    if (player.last !== null) {
      // At most 0.1 s of wall time per frame: no jump after the tab was hidden.
      let t = player.t + Math.min(Math.max(now - player.last, 0), 100) / 1000 * player.speed;
      if (t > T1) t = T0 + (t - T1);
      setTime(t);
    }
    player.last = now;
    ++player.frames;
    player.timer = window.setTimeout(frame, 16);
  }
  function play() {
    if (player.playing) return;
    player.playing = true; player.last = null;
    playButton.textContent = '❚❚ pause';
    frame();
  }
  function pause() {
    player.playing = false;
    if (player.timer) window.clearTimeout(player.timer);
    player.timer = null;
    playButton.textContent = '▶ play';
  }
  playButton.addEventListener('click', () => (player.playing ? pause() : play()));
  speed.addEventListener('change', () => { player.speed = Number(speed.value); });
  scrub.addEventListener('input', () => { pause(); setTime(T0 + Number(scrub.value) / 1000 * (T1 - T0)); });
  document.addEventListener('keydown', e => {
    if (e.target && (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT')) return;
    if (e.key === ' ') { e.preventDefault(); player.playing ? pause() : play(); }
    const step = (T1 - T0) / (N - 1);
    if (e.key === 'ArrowRight') { pause(); setTime(player.t + step); }
    if (e.key === 'ArrowLeft') { pause(); setTime(player.t - step); }
  });
  window.addEventListener('resize', () => setTime(player.t));
  setTime(T0);

  window.bipedgenReport = {
    setTime: setTime, play: play, pause: pause, player: player, charts: charts,
    views: VIEWS, view3d: view3d, errors: ERRORS, warnings: WARNINGS,
  };
})();
