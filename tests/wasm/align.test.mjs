// The worker's alignment API (stages 3–4): align merges and aligns the spheres of slots A and B by
// a pairing, as `spheremorph align --json` does, and alignSpheres hands out one pair's spheres
// before and after the exact alignment for the page's view. A refusal comes back as an answer.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { loadCore, loadFile, repo } from './load-module.mjs';

const Module = await loadCore();
const builtins = path.join(repo, 'public/characters');
// The page's default pair, loaded from its GLB files as the page does. (Of the quadruped and the
// hexapod from their files, Hips–Body and Head–Head still meet the exact alignment's fold limit.)
const biped = path.join(builtins, 'biped.glb');
const quadruped = path.join(builtins, 'quadruped.glb');

/** A Core with the biped in A and the quadruped in B, segmented (and parameterized if told). */
function coreWith({ param = true } = {}) {
  const core = new Module.Core();
  for (const [slot, file] of [['A', biped], ['B', quadruped]]) {
    assert.ok(existsSync(file), `${file} missing: run build/native/spheremorph generate public/characters`);
    assert.equal(loadFile(core, slot, file).answer.ok, true);
    assert.equal(JSON.parse(core.segment(slot, null)).ok, true);
    if (param) assert.equal(JSON.parse(core.param(slot, null)).ok, true);
  }
  return core;
}

const align = (core, pairs, options = {}, progress = null) =>
  JSON.parse(core.align(JSON.stringify({ pairs }), JSON.stringify(options), progress));

/** Checks one side of alignSpheres: points are triples, every index names a point. */
function checkSide(side, label) {
  for (const [points, indices, boundary] of [['before', 'beforeIndices', 'beforeBoundary'], ['after', 'afterIndices', 'afterBoundary']]) {
    assert.ok(side[points] instanceof Float32Array, `${label}.${points}`);
    assert.ok(side[indices] instanceof Uint32Array, `${label}.${indices}`);
    assert.ok(side[boundary] instanceof Uint32Array, `${label}.${boundary}`);
    const V = side[points].length / 3;
    assert.ok(Number.isInteger(V) && V > 0, `${label}.${points} holds triples`);
    assert.ok(side[indices].length > 0 && side[indices].length % 3 === 0, `${label}.${indices} holds triangles`);
    assert.ok(side[boundary].length > 0 && side[boundary].length % 2 === 0, `${label}.${boundary} holds edges`);
    for (const i of side[indices]) assert.ok(i < V, `${label}.${indices}: ${i} < ${V}`);
    for (const i of side[boundary]) assert.ok(i < V, `${label}.${boundary}: ${i} < ${V}`);
    for (let v = 0; v < V; v++) {
      const r = Math.hypot(side[points][3 * v], side[points][3 * v + 1], side[points][3 * v + 2]);
      assert.ok(Math.abs(r - 1) < 1e-5, `${label}.${points}[${v}] is on the unit sphere (|p| = ${r})`);
    }
  }
  // The exact alignment inserts the other side's boundary vertices: never fewer points after.
  assert.ok(side.after.length >= side.before.length, `${label}: after has the merged sphere's vertices and more`);
}

// One parameterized pair for all tests (stage 2 in WASM takes seconds per character).
const shared = coreWith();

test('a pairing stages 3–4 refuse and bad options answer ok: false with the reason', () => {
  const noRoot = align(shared, [['Head', 'Head']]);
  assert.equal(noRoot.ok, false);
  assert.match(noRoot.error, /the roots are not paired/, noRoot.error);
  // As checkPairs: the refusal names the pair that breaks ancestry, and its index.
  const refused = align(shared, [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L'], ['Hand.L', 'Tail2']]);
  assert.equal(refused.ok, false);
  assert.equal(refused.pair, 2);
  assert.match(refused.error, /^pair \(Hand.L, Tail2\): UpperArm.L is an ancestor of Hand.L/, refused.error);
  const badAlpha = align(shared, [['Hips', 'Hips']], { alpha: -1 });
  assert.equal(badAlpha.ok, false);
  assert.match(badAlpha.error, /α and β must be >= 0/, badAlpha.error);
  const badGamma = align(shared, [['Hips', 'Hips']], { gamma: -1 });
  assert.equal(badGamma.ok, false);
  assert.match(badGamma.error, /γ must be >= 0/, badGamma.error);
  const badType = align(shared, [['Hips', 'Hips']], { piecewise: 'yes' });
  assert.equal(badType.ok, false);
  assert.match(badType.error, /piecewise/);
  assert.equal(shared.alignSpheres(0), null, 'no alignment was kept');
});

test('without spheres on a side, align says what to run first', () => {
  const core = coreWith({ param: false });
  const missing = align(core, [['Hips', 'Hips'], ['Head', 'Head']]);
  assert.equal(missing.ok, false);
  assert.match(missing.error, /character A has no spheres \(run Parameterize on A first\)/);
  assert.equal(core.alignSpheres(0), null);
  core.delete();
});

test('biped / quadruped by Hips–Hips and Head–Head: aligned without folds, boundaries coincide', () => {
  const core = shared;
  const stages = new Set();
  const answer = align(core, [['Hips', 'Hips'], ['Head', 'Head']], { alpha: 0.8, beta: 0.2, piecewise: false }, (stage, f) => {
    assert.ok(f >= 0 && f <= 1, `fraction ${f}`);
    stages.add(stage);
  });
  assert.equal(answer.ok, true, answer.error);
  const a = answer.align;
  assert.equal(a.mode, 'hierarchical');
  assert.equal(a.alpha, 0.8);
  assert.equal(a.beta, 0.2);
  assert.equal(a.major_spheres, 2);
  assert.equal(a.inverted_after_merge, 0);
  assert.equal(a.inverted_after_alignment, 0);
  assert.ok(a.boundary_gap_max < 1e-9, `boundary gap ${a.boundary_gap_max} rad`);
  assert.deepEqual(a.spheres.map((s) => [s.joint_a, s.joint_b]), [['Hips', 'Hips'], ['Head', 'Head']]);
  assert.deepEqual([...stages].sort(), ['align', 'merge A', 'merge B']);

  const spheres = core.alignSpheres(1);
  assert.ok(spheres.frame instanceof Float32Array && spheres.frame.length === 9);
  checkSide(spheres.a, 'a');
  checkSide(spheres.b, 'b');
  assert.equal(spheres.a.after.length / 3, a.spheres[1].a.vertices);
  assert.equal(spheres.b.after.length / 3, a.spheres[1].b.vertices);
  assert.equal(core.alignSpheres(2), null);
  assert.equal(core.alignSpheres(-1), null);

  // A refused re-run keeps the result; a new segmentation drops it (it aligned the old spheres).
  assert.equal(align(core, [['Head', 'Head']]).ok, false);
  assert.notEqual(core.alignSpheres(0), null);
  assert.equal(JSON.parse(core.segment('A', null)).ok, true);
  assert.equal(core.alignSpheres(0), null);
  core.delete();
});
