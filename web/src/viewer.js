// The 3D view: renderer, lights, camera with orbit controls, the two characters side by side,
// the animation clock, and picking by click (a click, not an orbit drag): a bone, else the segment
// of a shown overlay.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { bonesNear, clickPointOf, projectPoints } from './bone-picking.js';

const NAME = 'viewer';
export const CLEAR_COLOUR = '#1d2430';
export const DISPLAY_HEIGHT = 1.8;
/** Where each side's character stands (scene x). */
export const STAND_X = Object.freeze({ A: -1.25, B: 1.25 });
/** The widest a character may stand (scene units), so that the two never overlap. */
export const STAND_WIDTH = 2.1;

/**
 * True when WebGL is drawn by a software rasterizer (SwiftShader, llvmpipe): multisampling then
 * costs about half the frame rate, so the view does without it.
 */
export function softwareRendered() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return false;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|software/i.test(renderer);
}

export class Viewer {
  /**
   * @param {HTMLElement} container
   * @param {object} options {onPick(side, joint), onPickNothing(), onPickSegment(hit),
   *                         onHoverSegment(hit or null)} (hit: {side, segment, x, y} of a shown
   *                         overlay under the pointer; a click that picks no bone picks nothing,
   *                         then the segment under it, if any)
   */
  constructor(container, { onPick = () => {}, onPickNothing = () => {}, onPickSegment = () => {}, onHoverSegment = () => {} } = {}) {
    this.container = container;
    this.onPick = onPick;
    this.onPickNothing = onPickNothing;
    this.onPickSegment = onPickSegment;
    this.onHoverSegment = onHoverSegment;
    this.raycaster = new THREE.Raycaster();
    try {
      this.renderer = new THREE.WebGLRenderer({ antialias: !softwareRendered() });
    } catch (err) {
      throw new Error(`${NAME}: WebGL is not available: ${err.message}`);
    }
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(CLEAR_COLOUR);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    container.prepend(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight('#dfe8ff', '#3a3226', 2.2));
    const sun = new THREE.DirectionalLight('#ffffff', 2.2);
    sun.position.set(2, 4, 3);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(35, 1, 0.05, 100);
    this.camera.position.set(0, DISPLAY_HEIGHT * 0.75, 6);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, DISPLAY_HEIGHT * 0.5, 0);
    this.controls.addEventListener('change', () => (this.dirty = true));

    this.views = { A: null, B: null };
    this.morph = null; // a MorphView, shown instead of the two characters while morphShown
    this.morphShown = false;
    this.morphDriver = null; // (dt) => void, run before the shown morph advances (its sweep of u)
    this.playing = true;
    this.dirty = true;
    this.timer = new THREE.Timer();
    this.timer.connect(document); // no jump in the clip after the tab was hidden

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    this.listenForClicks();
    this.listenForHover();
    this.renderer.setAnimationLoop((timestamp) => this.frame(timestamp));
  }

  /** Puts a CharacterView on a side (disposing the one it replaces). */
  setView(side, view) {
    this.views[side]?.dispose();
    this.views[side] = view;
    if (view) {
      view.root.visible = !this.morphShown;
      this.scene.add(view.root);
    }
    this.dirty = true;
  }

  /** Puts a MorphView in the centre (disposing the one it replaces; null: none). */
  setMorph(view) {
    this.morph?.dispose();
    this.morph = view;
    if (view) this.scene.add(view.root);
    this.showMorph(this.morphShown && Boolean(view));
  }

  /** Shows the morph instead of the two characters (and back). */
  showMorph(shown) {
    this.morphShown = shown && Boolean(this.morph);
    for (const view of Object.values(this.views)) if (view) view.root.visible = !this.morphShown;
    if (this.morph) this.morph.root.visible = this.morphShown;
    this.dirty = true;
  }

  setPlaying(playing) {
    this.playing = playing;
    this.timer.update();
    this.dirty = true;
  }

  redraw() {
    this.dirty = true;
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.container;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    // Frame both characters: a box about 4.8 wide and 2.5 high around the target.
    const half = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const distance = Math.max(1.25 / Math.tan(half), 2.4 / (Math.tan(half) * this.camera.aspect));
    const dir = this.camera.position.clone().sub(this.controls.target);
    if (dir.lengthSq() < 1e-9) dir.set(0, 0.25, 1);
    this.camera.position.copy(this.controls.target).addScaledVector(dir.normalize(), distance);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.dirty = true;
  }

  frame(timestamp) {
    this.timer.update(timestamp);
    const dt = Math.min(this.timer.getDelta(), 0.1);
    if (this.playing) {
      for (const view of Object.values(this.views)) view?.update(dt);
      if (this.morphShown) this.onMorphFrame(dt);
      this.dirty = true;
    }
    if (!this.dirty) return;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
  }

  /** Advances the shown morph, after its driver. */
  onMorphFrame(dt) {
    this.morphDriver?.(dt);
    this.morph.update(dt);
  }

  /** Screen (CSS pixel, page client coordinates) positions of a side's joints and click points. */
  screenJoints(side) {
    const view = this.views[side];
    if (!view) return [];
    this.camera.updateMatrixWorld();
    const rect = this.renderer.domElement.getBoundingClientRect();
    const screen = projectPoints(view.jointPositions(), this.camera, rect);
    return screen.map((s, j) => ({ ...s, click: clickPointOf(screen, view.parents, j) }));
  }

  /** The bones of both sides near a client point, nearest first: [{side, joint, distance}]. */
  bonesAt(x, y) {
    const hits = [];
    if (this.morphShown) return hits; // the characters are hidden
    for (const side of ['A', 'B']) {
      const view = this.views[side];
      if (!view) continue;
      const screen = this.screenJoints(side);
      for (const hit of bonesNear(screen, view.parents, x, y)) hits.push({ side, ...hit });
    }
    return hits.sort((a, b) => a.distance - b.distance);
  }

  /** The segment of a shown overlay under a client point, nearest first: {side, segment, x, y} or null. */
  segmentAt(x, y) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1, 1 - ((y - rect.top) / rect.height) * 2);
    this.camera.updateMatrixWorld();
    this.raycaster.setFromCamera(ndc, this.camera);
    let best = null;
    if (this.morphShown) return best;
    for (const side of ['A', 'B']) {
      const hit = this.views[side]?.segmentAt(this.raycaster);
      if (hit && (!best || hit.distance < best.distance)) best = { side, segment: hit.segment, distance: hit.distance };
    }
    return best && { side: best.side, segment: best.segment, x, y };
  }

  /** Screen (client) positions of world points: [{x, y, visible}]. */
  project(points) {
    this.camera.updateMatrixWorld();
    return projectPoints(points, this.camera, this.renderer.domElement.getBoundingClientRect());
  }

  listenForHover() {
    const canvas = this.renderer.domElement;
    let at = null;
    let scheduled = false;
    const look = () => {
      scheduled = false;
      if (at) this.onHoverSegment(this.segmentAt(at.x, at.y));
    };
    canvas.addEventListener('pointermove', (event) => {
      at = { x: event.clientX, y: event.clientY };
      if (!scheduled) {
        scheduled = true;
        requestAnimationFrame(look); // one raycast per frame at most
      }
    });
    canvas.addEventListener('pointerleave', () => {
      at = null;
      this.onHoverSegment(null);
    });
  }

  listenForClicks() {
    const canvas = this.renderer.domElement;
    let down = null;
    canvas.addEventListener('pointerdown', (event) => {
      down = event.button === 0 ? { x: event.clientX, y: event.clientY } : null;
    });
    canvas.addEventListener('pointerup', (event) => {
      if (!down || Math.hypot(event.clientX - down.x, event.clientY - down.y) > 4) return;
      down = null;
      const [hit] = this.bonesAt(event.clientX, event.clientY);
      if (hit) {
        this.onPick(hit.side, hit.joint);
        return;
      }
      this.onPickNothing();
      const segment = this.segmentAt(event.clientX, event.clientY);
      if (segment) this.onPickSegment(segment);
    });
  }
}
