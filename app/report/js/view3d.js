// The optional 3-D view (three.js, when the page has it and the browser has
// WebGL): the same robot as the 2-D views, with an orbiting camera.
window.bipedgen.view3d = (function () {
  'use strict';

  const { el, COLORS } = window.bipedgen.common;
  const LEG_COLOR = COLORS.leg, CG_COLOR = COLORS.cg, ZMP_COLOR = COLORS.zmp, POLY_EDGE = COLORS.polyEdge;

  // {update(P), canvas}, or null (with a note in its place) without three.js or WebGL.
  function build(data, extent) {
    const D = data.D;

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
  }

  return { build: build };
})();
