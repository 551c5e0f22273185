// The robot at a time of the run, from its columns: joints, soles, support
// polygon, CG and ZMP in O (for the 2-D and 3-D views).
window.bipedgen.robot = (function () {
  'use strict';

  const { LEGS, locate, value } = window.bipedgen.common;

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
  function point(data, prefix, at, base) {
    const col = data.col;
    const p = [value(col('run', prefix + '_x_m'), at), value(col('run', prefix + '_y_m'), at), value(col('run', prefix + '_z_m'), at)];
    return base ? [p[0] + base[0], p[1] + base[1], p[2] + base[2]] : p;
  }
  // The sole's corners: foot f ({length_m, width_m}) at S, turned as the leg's joints q turn it.
  function sole(f, S, q) {
    const R = rotation(q), a = f.length_m / 2, b = f.width_m / 2;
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
  // Where everything is at time t, in O: the legs' joints and soles, the
  // support polygon, the CG and the ZMP, and the phase.
  function pose(data, t) {
    const D = data.D, col = data.col;
    const at = locate(data.T, t), k = data.nearest(at);
    const O_R = point(data, 'O_R', at);
    const legs = [0, 1].map(j => {
      const L = LEGS[j];
      const chain = [];
      for (let p = 1; p <= 6; ++p) chain.push(point(data, 'R_J' + p + '_' + L, at, O_R));
      const S = point(data, 'R_S_' + L, at, O_R);
      chain.push(S);
      const q = [1, 2, 3, 4, 5, 6].map(n => value(col('run', 'th' + L + n + '_rad'), at));
      return { chain: chain, S: S, sole: sole(D.robot.foot[j], S, q), contact: col('run', 'contact_' + L)[k] > 0.5 };
    });
    const standing = legs.filter(l => l.contact);
    const support = hull([].concat(...(standing.length ? standing : [legs[col('run', 'support_leg_0L_1R')[k] > 0.5 ? 1 : 0]]).map(l => l.sole)));
    return {
      t: t, k: k, O_R: O_R, legs: legs, support: support,
      cg: point(data, 'O_CG', at), zmp: point(data, data.zmpForm, at),
      double: col('run', 'double_support')[k] > 0.5, supportLeg: col('run', 'support_leg_0L_1R')[k] > 0.5 ? 1 : 0,
    };
  }

  return { rotation: rotation, sole: sole, hull: hull, pose: pose };
})();
