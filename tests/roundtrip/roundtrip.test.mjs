// GLB export: every character in ../shared/characters (and every built-in) goes through
// `spheremorph convert`; the Khronos validator finds no error the input did not already have,
// and three.js loads the result with the core's vertex, joint and clip counts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync, mkdtempSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import * as THREE from 'three';
import { threeCounts } from './three-counts.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const cli = path.join(repo, 'build/native/spheremorph');
const corpus = process.env.SPHEREMORPH_CHARACTERS || path.resolve(repo, '../shared/characters');
const out = mkdtempSync(path.join(tmpdir(), 'spheremorph-roundtrip-'));

async function errorCodes(bytes, uri) {
  const report = await validator.validateBytes(new Uint8Array(bytes), { uri, maxIssues: 0 });
  const codes = new Map();
  for (const m of report.issues.messages) if (m.severity === 0) codes.set(m.code, (codes.get(m.code) ?? 0) + 1);
  return codes;
}

async function checkRoundTrip(file) {
  const name = path.basename(file);
  const converted = path.join(out, name.replace(/\.(glb|gltf)$/, '.out.glb'));
  execFileSync(cli, ['convert', file, converted]);
  const input = readFileSync(file);
  const output = readFileSync(converted);
  const before = await errorCodes(input, name);
  const after = await errorCodes(output, path.basename(converted));
  const fresh = [...after.keys()].filter((code) => !before.has(code));
  assert.deepEqual(fresh, [], `${name}: new validator errors ${JSON.stringify(Object.fromEntries(after))}`);

  const inspected = JSON.parse(execFileSync(cli, ['inspect', file, '--json'], { encoding: 'utf8' }));
  const seen = await threeCounts(output);
  const original = await threeCounts(input);
  // The surface is drawn where the input's is (same rest-pose box, to 1e-4 of its diagonal).
  const tolerance = 1e-4 * original.box.getSize(new THREE.Vector3()).length();
  for (const corner of ['min', 'max'])
    assert.ok(seen.box[corner].distanceTo(original.box[corner]) <= tolerance,
      `${name}: rest-pose surface moved: ${seen.box[corner].toArray()} vs ${original.box[corner].toArray()}`);
  const exported = JSON.parse(execFileSync(cli, ['inspect', converted, '--json'], { encoding: 'utf8' }));
  assert.deepEqual(exported.skeleton.map((j) => j.name), inspected.skeleton.map((j) => j.name),
    `${name}: pairing names survive the round trip`);
  assert.equal(seen.vertices, inspected.vertices, `${name}: welded vertices in three.js`);
  assert.equal(seen.joints, inspected.joints, `${name}: joints in three.js`);
  assert.equal(seen.clips, inspected.clips.length, `${name}: clips in three.js`);
  return { before: Object.fromEntries(before), after: Object.fromEntries(after) };
}

const corpusFiles = existsSync(corpus) ? readdirSync(corpus).filter((f) => /\.(glb|gltf)$/.test(f)).sort() : [];
test('corpus round trip', { skip: corpusFiles.length === 0 && `${corpus} is absent: the corpus round trip needs ../shared/characters` }, async (t) => {
  for (const f of corpusFiles) await t.test(f, async () => { await checkRoundTrip(path.join(corpus, f)); });
});

test('built-in characters are valid glTF', async (t) => {
  for (const id of ['biped', 'quadruped', 'hexapod']) {
    await t.test(id, async () => {
      const file = path.join(repo, 'public/characters', `${id}.glb`);
      assert.ok(existsSync(file), `${file} missing: run build/native/spheremorph generate public/characters`);
      const codes = await errorCodes(readFileSync(file), `${id}.glb`);
      assert.deepEqual(Object.fromEntries(codes), {});
      await checkRoundTrip(file);
    });
  }
});
