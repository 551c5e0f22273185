// The report page's self-test, appended to the page by the browser test
// (browser_test.cc) after the page's own script: it renders everything, plays
// the animation for 500 ms and writes its verdict into document.title
// ("REPORT-OK {json}" or "REPORT-FAIL {json}"), which the test reads.
(function () {
  'use strict';

  function finishSelfTest(ok, verdict) {
    const text = (ok ? 'REPORT-OK ' : 'REPORT-FAIL ') + JSON.stringify(verdict);
    document.title = text;
    const pre = document.createElement('pre');
    pre.id = 'selftest-verdict';
    pre.hidden = true;
    pre.textContent = text;
    document.body.appendChild(pre);
  }

  const R = window.bipedgenReport;
  if (!R || R.failed) {
    finishSelfTest(false, { stage: R ? R.failed : 'the page script did not run', errors: R ? R.errors : [] });
    return;
  }
  const ERRORS = R.errors, WARNINGS = R.warnings, VIEWS = R.views, view3d = R.view3d;
  const charts = R.charts, player = R.player, setTime = R.setTime, play = R.play, pause = R.pause;

  // Pixels are read from a copy, so the drawn canvases are never read back.
  function pixels(canvas) {
    const probe = document.createElement('canvas');
    probe.width = canvas.width; probe.height = canvas.height;
    const g = probe.getContext('2d', { willReadFrequently: true });
    g.drawImage(canvas, 0, 0);
    return g.getImageData(0, 0, probe.width, probe.height).data;
  }
  // Pixels drawn: not transparent and not the views' background (#fbfbfb).
  function painted(canvas) {
    if (!canvas.width || !canvas.height) return 0;
    const px = pixels(canvas);
    let n = 0;
    for (let i = 0; i < px.length; i += 16)
      if (px[i + 3] > 0 && !(px[i] === 0xfb && px[i + 1] === 0xfb && px[i + 2] === 0xfb)) ++n;
    return n;
  }
  function checksum(canvas) {
    const px = pixels(canvas);
    let s = 0;
    for (let i = 0; i < px.length; i += 7) s = (s * 31 + px[i]) % 1000000007;
    return s;
  }
  function chartReport(st) {
    const c = st.chart;
    const sets = c.data.datasets.map((ds, k) => {
      const meta = c.getDatasetMeta(k);
      const drawn = meta.data.filter(e => isFinite(e.x) && isFinite(e.y)).length;
      const n = ds.data.length;
      const plotted = ds.data.filter(p => p.x !== null && p.y !== null).length;  // not gaps or masked rows
      const pick = [0, Math.floor(n / 3), Math.floor((2 * n) / 3), n - 1].filter((v, i, a) => v >= 0 && a.indexOf(v) === i);
      const s = ds.bipedgen;
      return {
        label: ds.label, n: n, plotted: plotted, drawn: drawn,
        source: s.points ? null : { table: s.table, x: s.x, y: s.y, sx: s.sx, sy: s.sy, oy: s.oy, mask: s.mask || null },
        samples: pick.map(i => ({ i: i, x: ds.data[i].x, y: ds.data[i].y })),
      };
    });
    const ok = sets.length > 0 && sets.every(s => s.drawn >= Math.min(2, s.plotted)) && sets.some(s => s.drawn >= 2);
    return { id: st.spec.id, title: st.spec.title, painted: painted(c.canvas), ok: ok, datasets: sets };
  }
  window.setTimeout(() => {
    try {
      const side = VIEWS[1].canvas;
      setTime(player.t);
      const before = checksum(side), t0 = player.t, frames0 = player.frames;
      play();
      window.setTimeout(() => {
        try {
          const t1 = player.t, frames = player.frames - frames0;
          pause();
          const after = checksum(side);
          const reports = charts.map(chartReport);
          const verdict = {
            charts: reports.length,
            rendered: reports.filter(r => r.ok && r.painted > 0).length,
            empty: reports.filter(r => !(r.ok && r.painted > 0)).map(r => r.id),
            views: VIEWS.map(v => ({ id: v.id, painted: painted(v.canvas) })),
            view3d: view3d ? 'webgl' : 'not available',
            animation: { t0: t0, t1: t1, frames: frames, advanced: t1 > t0 && frames > 1, view_changed: before !== after },
            errors: ERRORS.slice(),
            warnings: WARNINGS.slice(0, 20),
            figures: reports,
          };
          const ok = verdict.rendered === verdict.charts && verdict.views.every(v => v.painted > 0) &&
            verdict.animation.advanced && verdict.animation.view_changed && verdict.errors.length === 0;
          finishSelfTest(ok, verdict);
        } catch (e) {
          finishSelfTest(false, { stage: 'verdict', error: String(e), errors: ERRORS });
        }
      }, 500);
    } catch (e) {
      finishSelfTest(false, { stage: 'play', error: String(e), errors: ERRORS });
    }
  }, 50);
})();
