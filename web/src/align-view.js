// One pair of corresponding spheres after stages 3–4, on its own canvas (as figure 6.3 of the
// reference): both characters' meshes on the same sphere, A's edges in one colour and B's in
// another, their boundary loops (the parent loop and the children's loops) as thick bright lines;
// before the exact alignment (after the rigid one) or after it, when the boundaries coincide. The
// pair's frame is turned into bind space by A's sphere frame, so the sphere lies as A's segment
// does, and is first seen across its first boundary loop; drag to turn it.
import * as THREE from 'three';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { SphereCanvas, disposeGroup, edgePositions, framed, meanDirection } from './sphere-canvas.js';

const NAME = 'align-view';
export const PHASES = Object.freeze(['before', 'after']);
/** The colours of the view, also for its legend: per side its edges and its boundary loops. */
export const ALIGN_COLOURS = Object.freeze({
  A: { edges: '#ff9a2e', boundary: '#ffe94a' },
  B: { edges: '#2ec8ff', boundary: '#ff3ddc' },
});
const BOUNDARY_WIDTH = 3; // pixels

/** Checks one side of a pair (see Core::alignSpheres) in one phase; throws what is wrong. */
function checkSide(side, phase, label) {
  const points = side?.[phase];
  const indices = side?.[`${phase}Indices`];
  const boundary = side?.[`${phase}Boundary`];
  if (![points, indices, boundary].every((a) => ArrayBuffer.isView(a))) throw new Error(`${NAME}: ${label} lacks its ${phase} arrays`);
  const v = points.length / 3;
  const problem =
    !Number.isInteger(v) || indices.length % 3 ? 'points or triangles are not triples'
      : boundary.length % 2 ? 'the boundary edges are not pairs'
        : indices.some((i) => i >= v) || boundary.some((i) => i >= v) ? 'an index is out of range'
          : '';
  if (problem) throw new Error(`${NAME}: ${label} is malformed (${phase}): ${problem}`);
}

/** Line segment positions of index pairs into points. */
function pairPositions(points, pairs) {
  const out = new Float32Array(3 * pairs.length);
  for (let k = 0; k < pairs.length; k++) out.set(points.subarray(3 * pairs[k], 3 * pairs[k] + 3), 3 * k);
  return out;
}

export class AlignView extends SphereCanvas {
  /** @param {HTMLCanvasElement} canvas  drawn at its CSS size */
  constructor(canvas) {
    // The backdrop hides the far side: two meshes seen through the sphere would be unreadable.
    super(canvas, { name: NAME, backdropRadius: 0.97, hideBack: true });
    this.pairs = []; // the worker's aligned spheres, by pair
    this.built = new Map(); // `${pair}:${phase}` -> Group
    this.lineMaterials = new Set();
    this.shown = { pair: -1, phase: 'after' };
    this.resolution = new THREE.Vector2(1, 1);
  }

  /** The pairs of an alignment (the worker's `spheres`); shows none yet. */
  setPairs(pairs) {
    for (const group of this.built.values()) disposeGroup(group);
    this.built.clear();
    this.lineMaterials.clear();
    this.pairs = pairs;
    this.shown = { pair: -1, phase: this.shown.phase };
    this.backdrop.visible = false;
    this.render();
  }

  /**
   * Shows pair i (-1: none) before or after the exact alignment. The camera turns to the pair's
   * boundaries when the pair changes, not when only the phase does. Throws on a malformed pair.
   */
  show(i, phase = this.shown.phase) {
    if (!PHASES.includes(phase)) throw new Error(`${NAME}: phase must be 'before' or 'after', not ${String(phase)}`);
    const pair = i >= 0 && i < this.pairs.length ? i : -1;
    if (pair === this.shown.pair && phase === this.shown.phase) return;
    this.built.get(`${this.shown.pair}:${this.shown.phase}`)?.removeFromParent();
    const turned = pair !== this.shown.pair;
    this.shown = { pair, phase };
    this.backdrop.visible = pair >= 0;
    if (pair >= 0) {
      const key = `${pair}:${phase}`;
      if (!this.built.has(key)) this.built.set(key, this.build(this.pairs[pair], phase));
      const group = this.built.get(key);
      this.scene.add(group);
      if (turned) this.face(group.userData.facing);
    }
    this.render();
  }

  /** The three.js objects of one pair in one phase: per side its edges and its boundary loops. */
  build(pair, phase) {
    if (!ArrayBuffer.isView(pair?.frame) || pair.frame.length !== 9) throw new Error(`${NAME}: the pair lacks its 3 × 3 frame`);
    const group = new THREE.Group();
    for (const side of ['A', 'B']) {
      const data = pair[side.toLowerCase()];
      checkSide(data, phase, `${side}'s sphere`);
      const points = framed(data[phase], pair.frame);
      const colours = ALIGN_COLOURS[side];
      const edges = new THREE.BufferGeometry();
      edges.setAttribute('position', new THREE.BufferAttribute(edgePositions(points, data[`${phase}Indices`]), 3));
      group.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({ color: colours.edges, transparent: true, opacity: 0.75 })));
      const boundary = data[`${phase}Boundary`];
      const loops = new LineSegmentsGeometry().setPositions(pairPositions(points, boundary));
      const material = new LineMaterial({ color: colours.boundary, linewidth: BOUNDARY_WIDTH });
      material.resolution.copy(this.resolution);
      this.lineMaterials.add(material);
      const lines = new LineSegments2(loops, material);
      lines.renderOrder = 1; // over both meshes' edges
      group.add(lines);
      if (side === 'A') {
        // From a point of A's first boundary loop (the parent loop, if any), turned a little towards
        // A's mesh: the loop crosses the view near its middle, the mesh beside it.
        const onLoop = boundary.length ? new THREE.Vector3().fromArray(points, 3 * boundary[0]) : new THREE.Vector3();
        group.userData.facing = meanDirection(points, data[`${phase}Indices`]).add(onLoop.multiplyScalar(2)).normalize();
      }
    }
    return group;
  }

  resized(width, height) {
    this.resolution.set(width, height);
    for (const material of this.lineMaterials) material.resolution.copy(this.resolution);
  }
}
