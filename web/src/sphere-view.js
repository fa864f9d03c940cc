// One segment's sphere on its own canvas: the core's spherical embedding of the segment's mesh
// (stage 2), its own triangles coloured by area distortion (Eq. 7.2) under their edges, the
// shields (the children's fans) and the parent-side cap drawn faintly. The sphere is turned into
// bind space by the joint's frame, so it lies as its segment does on the character, and is first
// seen from where its own triangles are; drag to turn it. Draws only when something changed.
import * as THREE from 'three';
import { distortionColours } from './distortion-colours.js';
import { SphereCanvas, cornerPositions, disposeGroup, edgePositions, framed, meanDirection } from './sphere-canvas.js';

const NAME = 'sphere-view';
const EDGE_COLOUR = '#1b2230';
const FAINT_COLOUR = '#8c98a8';
const SPHERE_ARRAYS = ['sphere', 'frame', 'ownIndices', 'areaDistortion', 'shieldIndices', 'capIndices'];

/** Checks a sphere mesh of the worker's (typed arrays); throws what is wrong. */
function checkSphere(mesh) {
  const missing = SPHERE_ARRAYS.filter((key) => !ArrayBuffer.isView(mesh?.[key]));
  if (missing.length) throw new Error(`${NAME}: the sphere lacks ${missing.join(', ')}`);
  const v = mesh.sphere.length / 3;
  const own = mesh.ownIndices.length / 3;
  const indices = [mesh.ownIndices, mesh.shieldIndices, mesh.capIndices];
  const problem =
    !Number.isInteger(v) || indices.some((a) => a.length % 3) ? 'points or indices are not triples'
      : mesh.frame.length !== 9 ? 'the frame is not 3 × 3'
        : mesh.areaDistortion.length !== own ? `${mesh.areaDistortion.length} distortions for ${own} own triangles`
          : indices.some((a) => a.some((i) => i >= v)) ? 'an index is out of range'
            : '';
  if (problem) throw new Error(`${NAME}: the sphere is malformed: ${problem}`);
}

/** The three.js objects of one sphere: a Group of own faces, their edges and the faint rest. */
function buildSphere(mesh) {
  checkSphere(mesh);
  const points = framed(mesh.sphere, mesh.frame); // bind-space directions: frame · sphere point
  const group = new THREE.Group();
  // Where the segment's own triangles are, on average: the view turns there first.
  group.userData.facing = meanDirection(points, mesh.ownIndices);

  const own = new THREE.BufferGeometry();
  own.setAttribute('position', new THREE.BufferAttribute(cornerPositions(points, mesh.ownIndices), 3));
  const perTriangle = distortionColours(mesh.areaDistortion);
  const colours = new Float32Array(3 * mesh.ownIndices.length);
  for (let c = 0; c < mesh.ownIndices.length; c++) colours.set(perTriangle.subarray(3 * ((c / 3) | 0), 3 * ((c / 3) | 0) + 3), 3 * c);
  own.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  // Unlit: the colours are the map's; the edges push the faces back so that they stay on top.
  const faces = new THREE.MeshBasicMaterial({ vertexColors: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
  group.add(new THREE.Mesh(own, faces));
  const edges = new THREE.BufferGeometry();
  edges.setAttribute('position', new THREE.BufferAttribute(edgePositions(points, mesh.ownIndices), 3));
  group.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({ color: EDGE_COLOUR, transparent: true, opacity: 0.55 })));

  const restIndices = new Uint32Array(mesh.shieldIndices.length + mesh.capIndices.length);
  restIndices.set(mesh.shieldIndices);
  restIndices.set(mesh.capIndices, mesh.shieldIndices.length);
  if (restIndices.length) {
    const rest = new THREE.BufferGeometry();
    rest.setAttribute('position', new THREE.BufferAttribute(cornerPositions(points, restIndices), 3));
    const faint = new THREE.MeshBasicMaterial({ color: FAINT_COLOUR, transparent: true, opacity: 0.22, depthWrite: false });
    group.add(new THREE.Mesh(rest, faint));
    const restEdges = new THREE.BufferGeometry();
    restEdges.setAttribute('position', new THREE.BufferAttribute(edgePositions(points, restIndices), 3));
    group.add(new THREE.LineSegments(restEdges, new THREE.LineBasicMaterial({ color: FAINT_COLOUR, transparent: true, opacity: 0.3 })));
  }
  return group;
}

export class SphereView extends SphereCanvas {
  /** @param {HTMLCanvasElement} canvas  drawn at its CSS size */
  constructor(canvas) {
    super(canvas, { name: NAME });
    this.spheres = []; // the worker's sphere meshes, by segment
    this.built = new Map(); // segment -> Group, built when first shown
    this.shown = -1;
  }

  /** The spheres of a parameterization (the worker's `spheres`, by segment); shows none yet. */
  setSpheres(spheres) {
    for (const group of this.built.values()) disposeGroup(group);
    this.built.clear();
    this.spheres = spheres;
    this.shown = -1;
    this.backdrop.visible = false;
    this.render();
  }

  /** Shows segment i's sphere (-1: none). Throws (with this module's name) on a malformed sphere. */
  show(i) {
    const next = i >= 0 && i < this.spheres.length ? i : -1;
    if (next === this.shown) return;
    this.built.get(this.shown)?.removeFromParent();
    this.shown = next;
    this.backdrop.visible = next >= 0;
    if (next >= 0) {
      if (!this.built.has(next)) this.built.set(next, buildSphere(this.spheres[next]));
      const group = this.built.get(next);
      this.scene.add(group);
      this.face(group.userData.facing);
    }
    this.render();
  }
}
