// The three 2-D views of the robot (front, side, top) drawn on canvases:
// legs, trunk, soles, support polygon, CG and ZMP; the footholds and the ZMP's
// path in the top view.
window.bipedgen.views = (function () {
  'use strict';

  const { COLORS } = window.bipedgen.common;
  const LEG_COLOR = COLORS.leg, CG_COLOR = COLORS.cg, ZMP_COLOR = COLORS.zmp;
  const POLY_COLOR = COLORS.poly, POLY_EDGE = COLORS.polyEdge;

  // The views over the run's extent; returns them ({id, canvas, ...}), the
  // extent and draw(P) for a pose of bipedgen.robot.pose.
  function build(data) {
    const D = data.D, col = data.col, T = data.T, N = data.N, ZMP_FORM = data.zmpForm;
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
    return { views: VIEWS, extent: extent, draw: P => { for (const view of VIEWS) drawView(view, P); } };
  }

  return { build: build };
})();
