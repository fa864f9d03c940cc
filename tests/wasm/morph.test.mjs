// The worker's morph API (stages 3–5): morph aligns slots A and B as align does, builds their
// common mesh, simplified by default as the page draws it, and answers `spheremorph morph --json`'s
// figures; takeMorphGlb hands the morph GLB over once. A refused pairing is an answer.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { loadCore, loadFile, repo } from './load-module.mjs';

const Module = await loadCore();
const builtins = path.join(repo, 'public/characters');

function coreWithDefaultPair() {
  const core = new Module.Core();
  for (const [slot, file] of [['A', 'biped.glb'], ['B', 'quadruped.glb']]) {
    const at = path.join(builtins, file);
    assert.ok(existsSync(at), `${at} missing: run build/native/spheremorph generate public/characters`);
    assert.equal(loadFile(core, slot, at).answer.ok, true);
    assert.equal(JSON.parse(core.segment(slot, null)).ok, true);
    assert.equal(JSON.parse(core.param(slot, null)).ok, true);
  }
  return core;
}

const morph = (core, pairs, options = {}, progress = null) =>
  JSON.parse(core.morph(JSON.stringify({ pairs }), JSON.stringify(options), progress));

test('morph of the default pair: one closed genus-0 common mesh, both sides exact, GLB handed over once', () => {
  const core = coreWithDefaultPair();
  assert.equal(core.takeMorphGlb(), null, 'no morph yet');
  const refused = morph(core, [['Head', 'Head']]);
  assert.equal(refused.ok, false);
  assert.equal(refused.pair, -1, refused.error);
  assert.match(refused.error, /root/);
  assert.match(morph(core, [['Hips', 'Hips']], { simplify: 'yes' }).error, /simplify must be true or false/);

  const stages = [];
  const answer = morph(core, [['Hips', 'Hips'], ['Head', 'Head']], {}, (stage, f) => {
    assert.ok(f >= 0 && f <= 1, `fraction ${f}`);
    if (stages.at(-1) !== stage) stages.push(stage);
  });
  assert.equal(answer.ok, true, answer.error);
  const m = answer.morph;
  assert.deepEqual([...new Set(stages)], ['merge A', 'merge B', 'align', 'relax', 'remesh', 'simplify', 'measure', 'write']);
  assert.equal(m.mode, 'hierarchical');
  assert.equal(m.major_spheres, 2);
  assert.equal(m.closed, true);
  assert.equal(m.manifold, true);
  assert.equal(m.genus, 0);
  assert.equal(m.pieces, 1);
  assert.equal(m.inverted, 0, 'no inverted triangle on any sphere');
  // Simplified by default, within 0.2 % of each diagonal.
  assert.ok(m.simplify, 'simplified by default');
  assert.equal(m.simplify.triangles_after, m.common_triangles);
  assert.ok(m.common_triangles < m.simplify.triangles_before / 2, `${m.simplify.triangles_before} → ${m.common_triangles}`);
  assert.ok(m.hausdorff_a <= 0.002 && m.hausdorff_b <= 0.002, `Hausdorff ${m.hausdorff_a}, ${m.hausdorff_b}`);
  assert.ok(m.placement.scale > 0);
  for (const key of ['size_shape_mean_u05', 'size_shape_max', 'inverted_morphed_max', 'seconds', 'align_seconds']) {
    assert.equal(typeof m[key], 'number', key);
  }

  const glb = core.takeMorphGlb();
  assert.ok(glb instanceof Uint8Array);
  assert.equal(glb.length, m.glb_bytes);
  assert.equal(new TextDecoder().decode(glb.subarray(0, 4)), 'glTF');
  assert.equal(core.takeMorphGlb(), null, 'handed over once');

  // Unsimplified, the common mesh has exact endpoints.
  const exact = morph(core, [['Hips', 'Hips'], ['Head', 'Head']], { simplify: false }).morph;
  assert.equal(exact.simplify, undefined);
  assert.equal(exact.common_triangles, m.simplify.triangles_before);
  assert.ok(exact.hausdorff_a <= 1e-5 && exact.hausdorff_b <= 1e-5, `Hausdorff ${exact.hausdorff_a}, ${exact.hausdorff_b}`);
  core.delete();
});
