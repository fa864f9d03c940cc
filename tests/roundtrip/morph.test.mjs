// `spheremorph morph` (issue 6, item 4) on the page's default pair, the built-in biped and
// quadruped paired by roots and heads: the JSON's contract fields and item 2's figures, and
// OUT.glb — valid for the Khronos validator, A's side a skinned character that three.js loads,
// B's side alongside (its attributes on the same vertices, B itself embedded whole).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const cli = path.join(repo, 'build/native/spheremorph');
const out = mkdtempSync(path.join(tmpdir(), 'spheremorph-morph-'));

async function validatorErrors(bytes) {
  const report = await validator.validateBytes(new Uint8Array(bytes), { maxIssues: 0 });
  return report.issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer ?? ''}`);
}

function parseGlb(bytes) {
  const loader = new GLTFLoader();
  loader.register(() => ({ name: 'no-textures', loadTexture: () => Promise.resolve(new THREE.Texture()) }));
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
}

// The GLB's JSON chunk and binary chunk.
function glbChunks(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
  const binStart = 20 + jsonLength + 8;
  return { json, bin: bytes.subarray(binStart, binStart + view.getUint32(20 + jsonLength, true)) };
}

test('morph of the default pair: contract fields, an exact closed common mesh, a valid GLB', async () => {
  const pairs = path.join(out, 'pairs.json');
  writeFileSync(pairs, JSON.stringify({ pairs: [['Hips', 'Hips'], ['Head', 'Head']] }));
  const glb = path.join(out, 'morph.glb');
  const j = JSON.parse(execFileSync(cli, ['morph', 'builtin:biped', 'builtin:quadruped', '--pairs', pairs, '-o', glb, '--json'],
    { encoding: 'utf8' }));
  for (const field of ['common_vertices', 'common_triangles', 'hausdorff_a', 'hausdorff_b', 'inverted', 'size_shape_mean_u05',
    'size_shape_max', 'inverted_morphed_max', 'seconds'])
    assert.ok(field in j, `JSON has ${field}`);
  // The morph's figures: 0 at both ends, some distortion half way, the mean at ½ at most the peak.
  assert.equal(j.size_shape_by_u.length, 11);
  assert.equal(j.size_shape_by_u[0], 0);
  assert.equal(j.size_shape_by_u[10], 0);
  assert.ok(j.size_shape_mean_u05 > 0 && j.size_shape_mean_u05 < 1);
  assert.ok(j.size_shape_mean_u05 <= j.size_shape_max);
  assert.equal(j.inverted_by_u[0], 0);
  assert.equal(j.inverted_by_u[10], 0);
  // The triangles turned at some u: at least the most at one u, the spheres' own summed, and of
  // them those whose ends face away from each other.
  assert.ok(j.inverted_any_u >= j.inverted_morphed_max, `${j.inverted_any_u} turned, ${j.inverted_morphed_max} at most at one u`);
  assert.equal(j.spheres.reduce((s, x) => s + x.inverted_any_u, 0), j.inverted_any_u);
  assert.ok(j.inverted_any_u_opposite >= 0 && j.inverted_any_u_opposite <= j.inverted_any_u);
  // Creased back against the surface about them: per u, and the most over u.
  assert.equal(j.folded_by_u.length, 11);
  assert.equal(j.folded_morphed_max, Math.max(...j.folded_by_u));
  assert.ok(j.placement.scale > 0);
  assert.equal(j.mode, 'hierarchical');
  assert.equal(j.major_spheres, 2);
  assert.equal(j.inverted, 0);
  assert.ok(j.closed && j.manifold && j.genus === 0 && j.pieces === 1, JSON.stringify(j));
  assert.ok(j.hausdorff_a <= 1e-5 && j.hausdorff_b <= 1e-5, `Hausdorff ${j.hausdorff_a}, ${j.hausdorff_b}`);
  // Euler: a closed genus-0 triangle mesh has F = 2V − 4.
  assert.equal(j.common_triangles, 2 * j.common_vertices - 4);
  assert.equal(j.spheres.length, 2);
  assert.equal(j.spheres.reduce((s, x) => s + x.triangles, 0), j.common_triangles);

  const bytes = new Uint8Array(readFileSync(glb));
  assert.deepEqual(await validatorErrors(bytes), []);
  const { json, bin } = glbChunks(bytes);
  const ours = json.asset.extras.spheremorph;
  assert.equal(ours.morph_version, 1);
  assert.equal(ours.common_vertices, j.common_vertices);
  assert.equal(ours.common_triangles, j.common_triangles);
  assert.equal(ours.b_scale, j.placement.scale);
  assert.ok(Math.abs(Math.hypot(ours.b_rotation_x, ours.b_rotation_y, ours.b_rotation_z, ours.b_rotation_w) - 1) < 1e-9);

  // A's side: one skinned mesh on the biped's skeleton with its clip; every common vertex and
  // triangle is there, and B's attributes ride on the same vertices.
  const gltf = await parseGlb(bytes);
  const meshes = [];
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) meshes.push(o); });
  assert.ok(meshes.length >= 1);
  const biped = JSON.parse(execFileSync(cli, ['inspect', 'builtin:biped', '--json'], { encoding: 'utf8' }));
  assert.equal(meshes[0].skeleton.bones.length, biped.joints);
  assert.equal(gltf.animations.length, biped.clips.length);
  const common = new Set();
  let triangles = 0;
  for (const m of meshes) {
    const g = m.geometry;
    for (const name of ['_position_b', '_normal_b', '_texcoord_b', '_material_b', '_joints_b', '_weights_b', '_common_vertex'])
      assert.ok(g.getAttribute(name), `attribute ${name}`);
    assert.equal(g.getAttribute('_position_b').count, g.getAttribute('position').count);
    const ids = g.getAttribute('_common_vertex');
    for (let i = 0; i < ids.count; i++) common.add(ids.getX(i));
    triangles += g.index.count / 3;
    const w = g.getAttribute('_weights_b');
    for (let i = 0; i < w.count; i++) assert.ok(Math.abs(w.getX(i) + w.getY(i) + w.getZ(i) + w.getW(i) - 1) < 1e-5);
  }
  assert.equal(common.size, j.common_vertices);
  let top = -1;  // (not Math.max(...common): a call with one argument per vertex overflows the stack)
  for (const id of common) top = Math.max(top, id);
  assert.equal(top, j.common_vertices - 1);
  assert.equal(triangles, j.common_triangles);

  // B itself, embedded whole: a valid GLB with the quadruped's joints and clips.
  const view = json.bufferViews[ours.b_glb];
  const embedded = bin.slice(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength);
  assert.deepEqual(await validatorErrors(embedded), []);
  const b = await parseGlb(embedded);
  const quadruped = JSON.parse(execFileSync(cli, ['inspect', 'builtin:quadruped', '--json'], { encoding: 'utf8' }));
  const bones = new Set();
  b.scene.traverse((o) => { if (o.isSkinnedMesh) o.skeleton.bones.forEach((x) => bones.add(x)); });
  assert.equal(bones.size, quadruped.joints);
  assert.equal(b.animations.length, quadruped.clips.length);
  let maxJoint = 0;
  for (const m of meshes) {
    const jb = m.geometry.getAttribute('_joints_b');
    for (let i = 0; i < jb.count; i++) maxJoint = Math.max(maxJoint, jb.getX(i), jb.getY(i), jb.getZ(i), jb.getW(i));
  }
  assert.ok(maxJoint < quadruped.joints);
});

test('morph --simplify: both sides within 0.2 % of their diagonals, the counts before and after', async () => {
  const pairs = path.join(out, 'pairs-simplify.json');
  writeFileSync(pairs, JSON.stringify({ pairs: [['Hips', 'Hips'], ['Head', 'Head']] }));
  const j = JSON.parse(execFileSync(cli, ['morph', 'builtin:biped', 'builtin:quadruped', '--pairs', pairs, '--simplify', '--json'],
    { encoding: 'utf8' }));
  assert.ok(j.simplify.triangles_after < j.simplify.triangles_before / 2, JSON.stringify(j.simplify));
  assert.equal(j.simplify.triangles_after, j.common_triangles);
  assert.equal(j.simplify.vertices_after, j.common_vertices);
  assert.ok(j.closed && j.manifold && j.genus === 0 && j.pieces === 1, JSON.stringify(j));
  assert.ok(j.hausdorff_a <= 0.002 && j.hausdorff_b <= 0.002, `Hausdorff ${j.hausdorff_a}, ${j.hausdorff_b}`);
});
