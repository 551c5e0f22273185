// bipedgen report: draws the run's figures with Chart.js and animates the
// robot from the embedded data (window data block "bipedgen-data"). The
// figures are specified by bipedgen (app/report/report_data.cc): each dataset
// names the CSV columns it plots and the unit conversion (and, with "mask", a
// column whose zero rows are left out), so every number on the page is one of
// the run's own. This script ties the page's parts together (js/: common,
// robot, figures, views, view3d, loaded before it). window.bipedgenReport
// hands the player, the charts and the views to a script that drives the page
// (the browser test's self-test, tests/report/report_selftest.js).
(function () {
  'use strict';

  const B = window.bipedgen;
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
  const data = B.common.Data(D);
  const { el, fmt } = B.common;
  const T0 = data.T0, T1 = data.T1, N = data.N;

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

  // ---------------------------------------------------------------- figures and views
  const figures = B.figures.build(data, player, setTime);
  listeners.push(figures.drawCursors);
  const views = B.views.build(data);
  const view3d = B.view3d.build(data, views.extent);

  function drawAll(t) {
    const P = B.robot.pose(data, t);
    views.draw(P);
    if (view3d) view3d.update(P);
    clock.textContent = 't = ' + fmt(t, 3) + ' s (sample ' + (P.k + 1) + ' of ' + N + ') · ' +
      (P.double ? 'double support' : 'single support on ' + B.common.LEGS[P.supportLeg]) + ' · margin ' +
      fmt(1000 * data.col('run', 'margin_m')[P.k], 1) + ' mm';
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
    setTime: setTime, play: play, pause: pause, player: player, charts: figures.charts,
    views: views.views, view3d: view3d, errors: ERRORS, warnings: WARNINGS,
  };
})();
