// A unit sphere on its own canvas, for the views of spheres (sphere-view.js, align-view.js): the
// renderer, a camera orbiting the sphere (drag to turn it), a backdrop sphere so that the mesh
// reads as round, and drawing only when something changed. Also the geometry helpers they share.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CLEAR_COLOUR, softwareRendered } from './viewer.js';

const BACKDROP_COLOUR = '#2b3445';

/** Unique edges of triangles (indices into points) as line segment positions. */
export function edgePositions(points, indices) {
  const seen = new Set();
  const out = [];
  for (let t = 0; t < indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = indices[t + k];
      const b = indices[t + ((k + 1) % 3)];
      const key = a < b ? a * 4294967296 + b : b * 4294967296 + a;
      if (seen.has(key)) continue;
      seen.add(key);
      out.push(points[3 * a], points[3 * a + 1], points[3 * a + 2], points[3 * b], points[3 * b + 1], points[3 * b + 2]);
    }
  }
  return new Float32Array(out);
}

/** Non-indexed triangle positions (each triangle its own corners, for a colour per triangle). */
export function cornerPositions(points, indices) {
  const out = new Float32Array(3 * indices.length);
  for (let c = 0; c < indices.length; c++) out.set(points.subarray(3 * indices[c], 3 * indices[c] + 3), 3 * c);
  return out;
}

/** Points (3 per vertex) turned by a column-major 3 × 3 frame (as Matrix3.fromArray reads it). */
export function framed(points, frameArray) {
  const frame = new THREE.Matrix3().fromArray(frameArray);
  const out = new Float32Array(points.length);
  const p = new THREE.Vector3();
  for (let i = 0; i < out.length; i += 3) p.fromArray(points, i).applyMatrix3(frame).toArray(out, i);
  return out;
}

/** The mean direction of the points `indices` name (zero when there are none). */
export function meanDirection(points, indices) {
  const sum = new THREE.Vector3();
  const p = new THREE.Vector3();
  for (const k of indices) sum.add(p.fromArray(points, 3 * k));
  return sum.lengthSq() > 0 ? sum.normalize() : sum;
}

export function disposeGroup(group) {
  group.removeFromParent();
  group.traverse((object) => {
    object.geometry?.dispose();
    object.material?.dispose();
  });
}

export class SphereCanvas {
  /**
   * @param {HTMLCanvasElement} canvas  drawn at its CSS size
   * @param {object} options
   * @param {string} options.name  the module's name, for errors
   * @param {number} [options.backdropRadius]  a little inside the unit sphere
   * @param {boolean} [options.hideBack]  the backdrop hides what is behind it (writes depth);
   *   otherwise it is drawn first and hides nothing, so that flat (chord) triangles always show
   */
  constructor(canvas, { name, backdropRadius = 0.995, hideBack = false }) {
    this.canvas = canvas;
    try {
      this.renderer = new THREE.WebGLRenderer({ canvas, antialias: !softwareRendered() });
    } catch (err) {
      throw new Error(`${name}: WebGL is not available: ${err.message}`);
    }
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(CLEAR_COLOUR);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(30, 1, 0.1, 20);
    this.camera.position.set(0, 0.5, 4).setLength(4.2); // the unit sphere fills the view
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enablePan = false;
    this.controls.minDistance = 2.2;
    this.controls.maxDistance = 8;
    this.controls.addEventListener('change', () => this.render());
    const material = new THREE.MeshBasicMaterial({ color: BACKDROP_COLOUR, depthWrite: hideBack });
    this.backdrop = new THREE.Mesh(new THREE.SphereGeometry(backdropRadius, 48, 24), material);
    this.backdrop.renderOrder = -1;
    this.backdrop.visible = false;
    this.scene.add(this.backdrop);
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(canvas);
  }

  /** Turns the camera to look at the sphere from direction d (a unit vector; zero: from the front). */
  face(d) {
    const from = d.lengthSq() > 0.5 ? d.clone() : new THREE.Vector3(0, 0.12, 1);
    if (Math.abs(from.y) > 0.95) from.z += 0.3; // orbiting about y needs a direction off the pole
    this.camera.position.copy(from.normalize().multiplyScalar(this.camera.position.length()));
    this.controls.update();
  }

  /** Called with the drawing buffer's size in pixels after a resize (for pixel-wide lines). */
  resized() {}

  resize() {
    const { clientWidth: w, clientHeight: h } = this.canvas;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    const size = this.renderer.getDrawingBufferSize(new THREE.Vector2());
    this.resized(size.x, size.y);
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
