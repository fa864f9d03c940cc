// Reads a morph GLB (the core's io/morph_glb.h, `spheremorph morph -o`): its ordinary content is
// A's side of the common mesh, skinned to A's skeleton with A's clips; B's side rides on the same
// vertices as _POSITION_B, _NORMAL_B, _TEXCOORD_B, _COLOR_B, _MATERIAL_B, _JOINTS_B, _WEIGHTS_B;
// B itself (skeleton, clips, materials) is a GLB inside one bufferView, and B's placement in A's
// frame is in asset.extras.spheremorph. The page's Morph and a morph loaded back from a file both
// come through here, so both play the same.
import * as THREE from 'three';
import { parseGltf } from './character-view.js';

const NAME = 'morph-file';
/** The B attributes three.js gives (lower-cased glTF names) and what the morph view calls them. */
const B_ATTRIBUTES = Object.freeze({
  _position_b: 'positionB',
  _normal_b: 'normalB',
  _texcoord_b: 'uvB',
  _color_b: 'colorB',
  _material_b: 'materialB',
  _joints_b: 'jointsB',
  _weights_b: 'weightsB',
});
const REQUIRED = ['positionB', 'normalB', 'materialB', 'jointsB', 'weightsB'];

/** The number at extras[key], checked: finite. */
function numberAt(extras, key) {
  const value = extras[key];
  if (typeof value !== 'number' || !Number.isFinite(value)) throw new Error(`${NAME}: the morph's ${key} is missing or not a number`);
  return value;
}

/** B's placement in A's frame from asset.extras.spheremorph: a Matrix4 (placed B = s·R·B + t). */
function placementOf(extras) {
  const scale = numberAt(extras, 'b_scale');
  if (!(scale > 0)) throw new Error(`${NAME}: the morph's b_scale must be > 0, not ${scale}`);
  const q = new THREE.Quaternion(...['x', 'y', 'z', 'w'].map((c) => numberAt(extras, `b_rotation_${c}`))).normalize();
  const t = new THREE.Vector3(...['x', 'y', 'z'].map((c) => numberAt(extras, `b_translation_${c}`)));
  return { scale, rotation: q, translation: t, matrix: new THREE.Matrix4().compose(t, q, new THREE.Vector3(scale, scale, scale)) };
}

/**
 * The skinned meshes of A's side, each with B's attributes under the morph view's names; throws
 * naming what is missing.
 */
function morphMeshesOf(gltf) {
  const meshes = [];
  gltf.scene.traverse((object) => object.isSkinnedMesh && meshes.push(object));
  if (meshes.length === 0) throw new Error(`${NAME}: the morph has no skinned mesh (A's side)`);
  for (const mesh of meshes) {
    const { geometry } = mesh;
    for (const [from, to] of Object.entries(B_ATTRIBUTES)) {
      const attribute = geometry.getAttribute(from);
      if (!attribute) continue;
      geometry.setAttribute(to, attribute);
      geometry.deleteAttribute(from);
    }
    const missing = REQUIRED.filter((key) => !geometry.getAttribute(key));
    if (missing.length) {
      const names = Object.entries(B_ATTRIBUTES).filter(([, to]) => missing.includes(to)).map(([from]) => from.toUpperCase());
      throw new Error(`${NAME}: the morph's mesh ${mesh.name || '(unnamed)'} lacks ${names.join(', ')}`);
    }
  }
  return meshes;
}

/** B's skinned meshes; throws when B has none. */
function skinnedMeshesOf(gltf, what) {
  const meshes = [];
  gltf.scene.traverse((object) => object.isSkinnedMesh && meshes.push(object));
  if (meshes.length === 0) throw new Error(`${NAME}: ${what} has no skinned mesh`);
  return meshes;
}

/**
 * Parses a morph GLB. Resolves with {a: gltf (A's side), b: gltf (B), meshes: A's side's skinned
 * meshes (B's attributes renamed: positionB, normalB, uvB, colorB, materialB, jointsB, weightsB),
 * bMeshes: B's skinned meshes, placement: {scale, rotation, translation, matrix}, info: {common
 * vertices and triangles}}; rejects with what is wrong (not a GLB, not a morph, a part missing).
 */
export async function readMorph(bytes, name = 'the morph') {
  const a = await parseGltf(bytes, name);
  const extras = a.parser.json.asset?.extras?.spheremorph;
  if (!extras || typeof extras !== 'object') {
    throw new Error(`${NAME}: ${name} is a glTF but not a SphereMorph morph (it has no asset.extras.spheremorph)`);
  }
  if (extras.morph_version !== 1) throw new Error(`${NAME}: ${name} is a morph of version ${extras.morph_version}; this page reads version 1`);
  const view = extras.b_glb;
  if (!Number.isInteger(view) || !a.parser.json.bufferViews?.[view]) throw new Error(`${NAME}: ${name} has no bufferView b_glb holding B`);
  const meshes = morphMeshesOf(a);
  const placement = placementOf(extras);
  const bBytes = await a.parser.getDependency('bufferView', view);
  const b = await parseGltf(bBytes.slice(0), `B inside ${name}`);
  const bMeshes = skinnedMeshesOf(b, `B inside ${name}`);
  return {
    a,
    b,
    meshes,
    bMeshes,
    placement,
    info: { commonVertices: extras.common_vertices, commonTriangles: extras.common_triangles },
  };
}
