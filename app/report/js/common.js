// The report page's shared pieces: its data (tables of columns and the run's
// time span), interpolation in time, DOM building, the colours. The page's
// scripts go in this order: common, robot, figures, views, view3d, report.
window.bipedgen = window.bipedgen || {};
window.bipedgen.common = (function () {
  'use strict';

  const LEGS = ['L', 'R'];
  const COLORS = {
    leg: ['#1f5fbf', '#d0312d'], cg: '#2ca02c', zmp: '#c0399b',
    poly: 'rgba(60, 179, 113, 0.28)', polyEdge: '#2e8b57',
  };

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
  function fmt(x, digits) { return Number(x).toFixed(digits); }

  // The page's data block: its tables by name, col(table, name), the run's
  // times T (N samples from T0 to T1) and the ZMP form's column prefix.
  function Data(D) {
    const TABLES = {};
    for (const name of Object.keys(D.tables)) TABLES[name] = D.tables[name].columns;
    function col(table, name) {
      const t = TABLES[table];
      if (!t) throw new Error('no table ' + table);
      const c = t[name];
      if (!c) throw new Error('table ' + table + ' has no column ' + name);
      return c;
    }
    const T = TABLES.run.t_s, N = T.length;
    return {
      D: D, col: col, T: T, N: N, T0: T[0], T1: T[N - 1],
      zmpForm: D.meta.zmp_form === 'eq6' ? 'O_ZMP6' : 'O_ZMP5',
      nearest: at => (at.a < 0.5 ? at.i : Math.min(at.i + 1, N - 1)),  // the sample nearest to locate()'s at
    };
  }

  return { LEGS: LEGS, COLORS: COLORS, el: el, locate: locate, value: value, fmt: fmt, Data: Data };
})();
