// The worker's pairing API on segmented characters: checkPairs validates for stages 3–4 once both
// slots are segmented (validateMajorPairs, as `spheremorph check-pairs`) and names the pair and the
// reason of a refusal; suggestPairs is then fitted to the segment trees, so it validates.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import os from 'node:os';
import path from 'node:path';
import { loadCore, loadFile, repo } from './load-module.mjs';

const Module = await loadCore();
const cli = path.join(repo, 'build/native/spheremorph');
const builtins = path.join(repo, 'public/characters');
const corpus = process.env.SPHEREMORPH_CHARACTERS || path.resolve(repo, '../shared/characters');
const scratch = mkdtempSync(path.join(os.tmpdir(), 'spheremorph-pairs-'));

/** A Core with files `a` and `b` loaded into slots A and B (segmented unless told otherwise). */
function coreWith(a, b, { segment = true } = {}) {
  const core = new Module.Core();
  for (const [slot, file] of [['A', a], ['B', b]]) {
    assert.ok(existsSync(file), `${file} missing: run build/native/spheremorph generate public/characters`);
    assert.equal(loadFile(core, slot, file).answer.ok, true);
    if (segment) assert.equal(JSON.parse(core.segment(slot, null)).ok, true);
  }
  return core;
}

const check = (core, pairs) => JSON.parse(core.checkPairs(JSON.stringify({ pairs })));

/** What `spheremorph check-pairs A B --pairs` says of a pairing: its refusal, '' when it accepts. */
function cliRefusal(a, b, pairs) {
  const file = path.join(scratch, 'pairs.json');
  writeFileSync(file, JSON.stringify({ pairs }));
  try {
    execFileSync(cli, ['check-pairs', a, b, '--pairs', file], { encoding: 'utf8', stdio: 'pipe' });
    return '';
  } catch (err) {
    return String(err.stderr).trim().replace(/^error: /, '');
  }
}

const biped = path.join(builtins, 'biped.glb');
const quadruped = path.join(builtins, 'quadruped.glb');

test('on the built-in pair, segmented, a pairing that keeps ancestry is accepted with its major tree', () => {
  const core = coreWith(biped, quadruped);
  const answer = check(core, [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L'], ['Hand.L', 'FrontFoot.L']]);
  assert.equal(answer.ok, true, answer.error);
  assert.equal(answer.pairs, 3);
  assert.deepEqual(answer.major_tree.map((m) => [m.a, m.b, m.parent]), [
    ['Hips', 'Hips', null],
    ['UpperArm.L', 'FrontUpperLeg.L', ['Hips', 'Hips']],
    ['Hand.L', 'FrontFoot.L', ['UpperArm.L', 'FrontUpperLeg.L']],
  ]);
  // An unpaired segment merges into the sphere of its nearest paired ancestor.
  assert.ok(answer.major_tree[1].merged_a.includes('Forearm.L'), 'the forearm merges into the upper arm pair\'s sphere');
  assert.deepEqual(answer.major_tree[2].merged_a, []);
  core.delete();
});

test('refusals name the pair and the reason, as the command line does, and say which pair', () => {
  const core = coreWith(biped, quadruped);
  const cases = [
    // Ancestry: UpperArm.L is above Hand.L in A, FrontUpperLeg.L is not above Tail2 in B.
    {
      pairs: [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L'], ['Hand.L', 'Tail2']],
      pair: 2,
      error: "pair (Hand.L, Tail2): UpperArm.L is an ancestor of Hand.L in A's segment tree but FrontUpperLeg.L " +
        "is not an ancestor of Tail2 in B's",
    },
    // The other way round: Chest is above Head in B, Head is not above Chest in A.
    {
      pairs: [['Hips', 'Hips'], ['Chest', 'Head'], ['Head', 'Chest']],
      pair: 1,
      error: "pair (Chest, Head): Chest is an ancestor of Head in B's segment tree but Head is not an ancestor " +
        "of Chest in A's",
    },
    // A joint used twice (refused when the names are read).
    {
      pairs: [['Hips', 'Hips'], ['Chest', 'Chest'], ['Head', 'Chest']],
      pair: 2,
      error: 'pair (Head, Chest): Chest of B is used twice, also in pair (Chest, Chest)',
    },
    // The root segments not paired with each other.
    {
      pairs: [['Chest', 'Chest']],
      pair: -1,
      error: "the roots are not paired: A's root segment is Hips's (not paired), B's root segment is Hips's (not paired)",
    },
  ];
  for (const { pairs, pair, error } of cases) {
    const answer = check(core, pairs);
    assert.deepEqual(answer, { ok: false, error, pair }, JSON.stringify(pairs));
    assert.equal(cliRefusal(biped, quadruped, pairs), error, 'the same words on the command line');
  }
  // A refusal leaves the Core working: the next pairing is checked as usual.
  assert.equal(check(core, [['Hips', 'Hips']]).ok, true);
  core.delete();
});

test('without segmentations only the names are checked', () => {
  const core = coreWith(biped, quadruped, { segment: false });
  const answer = check(core, [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L'], ['Hand.L', 'Tail2']]);
  assert.deepEqual(answer, { ok: true, pairs: 3 });
  assert.deepEqual(check(core, [['Hips', 'NoSuchJoint']]), { ok: false, error: "pair 0: 'NoSuchJoint' is not a joint of B", pair: 0 });
  core.delete();
});

test('suggestPairs on segmented characters is fitted to the segment trees and validates', () => {
  const core = coreWith(biped, quadruped);
  const suggestion = JSON.parse(core.suggestPairs());
  assert.equal(suggestion.ok, true, suggestion.error);
  const { pairs } = suggestion.pairing;
  assert.deepEqual(pairs[0], ['Hips', 'Hips'], 'the root segments first');
  assert.ok(pairs.length > 4);
  const answer = check(core, pairs);
  assert.equal(answer.ok, true, answer.error);
  assert.equal(answer.major_tree.length, pairs.length);
  core.delete();
});

test('with the corpus: a main root owning no segment; the fitted suggestion pairs the root segments', {
  skip: !existsSync(path.join(corpus, 'fox.glb')) && `${corpus} is absent`,
}, () => {
  const fox = path.join(corpus, 'fox.glb');
  const core = coreWith(biped, fox);
  const answer = check(core, [['Hips', '_rootJoint']]);
  assert.equal(answer.ok, false);
  assert.equal(answer.pair, 0);
  assert.match(answer.error, /^pair \(Hips, _rootJoint\): _rootJoint of B owns no segment \(it is contracted into b_Hip_01's\)$/);
  const refused = check(core, [['Hips', 'b_Hip_01'], ['Spine', 'b_Root_00']]);
  assert.deepEqual(refused, {
    ok: false,
    pair: 1,
    error: "pair (Spine, b_Root_00): b_Root_00 of B owns no segment (it is contracted into b_Hip_01's)",
  });
  const { pairs } = JSON.parse(core.suggestPairs()).pairing;
  assert.deepEqual(pairs[0], ['Hips', 'b_Hip_01']);
  assert.equal(check(core, pairs).ok, true);
  core.delete();
});
