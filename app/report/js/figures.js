// The run's figures (Chart.js): each dataset is specified by bipedgen
// (app/report/report_data.cc) as the columns it plots and their scaling; the
// double-support windows shaded, a cursor at the player's time, the groups
// with the table of contents.
window.bipedgen.figures = (function () {
  'use strict';

  const { el, locate, value } = window.bipedgen.common;

  // Every figure of the page; returns the charts ({spec, chart, overlay})
  // and drawCursors(), which moves every cursor to player.t.
  function build(data, player, setTime) {
    const D = data.D, col = data.col, T0 = data.T0, T1 = data.T1;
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
    return { charts: charts, drawCursors: () => { for (const st of charts) drawCursor(st); } };
  }

  return { build: build };
})();
