// The actuator in 3D: the rod's centerline (metres, from the rod JSON) drawn as a tube of the
// actuator's radius, in millimetres, with a clamp at its root, a floor grid of 10 mm squares
// and 20 mm axes. Renders on demand (a change of shape or of the camera), not in a loop.
import * as THREE from 'three';
import { OrbitControls } from '/vendor/OrbitControls.js';

const MM = 1000;            // scene units are millimetres
export const TUBE_COLOR = 0xe0761c;

export class View3D {
  constructor(el) {
    this.el = el;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    el.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf7f9fb);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.5, 20000);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.render());

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(60, 160, 120);
    this.scene.add(sun);
    const fill = new THREE.DirectionalLight(0xffffff, 0.6);
    fill.position.set(-80, -40, -60);
    this.scene.add(fill);

    this.tubeMaterial = new THREE.MeshStandardMaterial({
      color: TUBE_COLOR, roughness: 0.55, metalness: 0.0, side: THREE.DoubleSide });
    this.clampMaterial = new THREE.MeshStandardMaterial({ color: 0x8a929c, roughness: 0.7 });
    this.cap = null;
    this.clamp = null;
    this.grid = null;
    this.axes = null;
    this.length = null;
    this.radius = null;

    this.resize();
    new ResizeObserver(() => { this.resize(); this.render(); }).observe(el);

    // The empty scene drawn at once, the floor of a 100 mm rod, and with it a stand-in tube
    // shrunk to nothing: its shaders compile and link now, while the server computes, not on
    // the first frame that shows the actuator (a quarter of a second in software GL).
    this.setFrame(0.1, 0.0024);
    this.tube = new THREE.Mesh(new THREE.TubeGeometry(
      new THREE.LineCurve3(new THREE.Vector3(0, 0, 0), new THREE.Vector3(1, 0, 0)), 2, 1, 8),
      this.tubeMaterial);
    this.tube.scale.setScalar(0);
    this.tube.frustumCulled = false;
    this.scene.add(this.tube);
    this.render();
    this.tube.visible = false;
    this.tube.scale.setScalar(1);
    this.tube.frustumCulled = true;
  }

  resize() {
    const w = Math.max(1, this.el.clientWidth), h = Math.max(1, this.el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  // The floor, the axes and the clamp for a rod of length L and tube radius R (metres); the
  // camera looks at the rod obliquely from the side it bends to (+y, the free scenario's up).
  setFrame(L, R) {
    const l = L * MM, r = R * MM;
    if (this.length === l && this.radius === r) return;
    const first = this.length === null;
    this.length = l;
    this.radius = r;
    for (const o of [this.grid, this.axes, this.clamp]) {
      if (o) { this.scene.remove(o); o.geometry?.dispose(); }
    }
    const floorY = -(r + 4);
    const size = Math.max(40, Math.ceil((1.8 * l) / 20) * 20);
    this.grid = new THREE.GridHelper(size, size / 10, 0x9aa4b0, 0xd3d8de);
    this.grid.position.set(l / 2, floorY, 0);
    this.scene.add(this.grid);
    this.axes = new THREE.AxesHelper(20);
    this.axes.position.set(0, floorY + 0.05, 3 * r + 6);
    this.scene.add(this.axes);
    const c = 2.6 * r;
    this.clamp = new THREE.Mesh(new THREE.BoxGeometry(Math.max(4, r * 2), c, c),
                                this.clampMaterial);
    this.clamp.position.set(-Math.max(4, r * 2) / 2, 0, 0);
    this.scene.add(this.clamp);
    if (first) this.orbit(-28, 22);
  }

  // Turn the camera about the rod's middle: azimuth from +z towards +x, elevation above the
  // floor, both in degrees.
  orbit(azimuthDeg, elevationDeg, distanceFactor = 1.25) {
    const l = this.length || 100;
    const target = new THREE.Vector3(0.45 * l, 0.18 * l, 0);
    const a = THREE.MathUtils.degToRad(azimuthDeg), e = THREE.MathUtils.degToRad(elevationDeg);
    // the rod's length across the narrower of the view's two angles
    const half = Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2));
    const d = distanceFactor * l / (2 * half * Math.min(1, this.camera.aspect));
    this.camera.position.set(target.x + d * Math.cos(e) * Math.sin(a), target.y + d * Math.sin(e),
                             target.z + d * Math.cos(e) * Math.cos(a));
    this.controls.target.copy(target);
    this.controls.update();
  }

  // A centerline: [[x, y, z], ...] in metres, N + 1 nodes; R the tube radius in metres.
  setShape(centerline, R) {
    const pts = centerline.map(p => new THREE.Vector3(p[0] * MM, p[1] * MM, p[2] * MM));
    const curve = new THREE.CatmullRomCurve3(pts, false, 'centripetal');
    const n = Math.min(400, Math.max(32, 2 * (pts.length - 1)));
    const geom = new THREE.TubeGeometry(curve, n, R * MM, 24, false);
    this.tube.geometry.dispose();
    this.tube.geometry = geom;
    this.tube.visible = true;
    // the sealed tip: a disc across the tube's end, facing along the last tangent
    const tip = pts[pts.length - 1], tangent = curve.getTangent(1).normalize();
    if (!this.cap) {
      this.cap = new THREE.Mesh(new THREE.CircleGeometry(1, 24), this.tubeMaterial);
      this.scene.add(this.cap);
    }
    this.cap.scale.setScalar(R * MM);
    this.cap.position.copy(tip);
    this.cap.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), tangent);
  }
}
