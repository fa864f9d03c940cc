// The bench page (web/bench.html): stage 2 in the real core worker, both modes, on one built-in.
// Nothing here is timed: the numbers only have to exist and be positive, the wait only bounds
// how long the core may take.
import { expect, test, tinyGltf } from './fixtures.js';

const BENCH_TIMEOUT = 150_000;

test('the bench page runs param and param-1 on the biped in the core worker', async ({ page }) => {
  test.setTimeout(BENCH_TIMEOUT + 30_000);
  await page.goto('/bench.html?input=builtin:biped&repeats=1', { waitUntil: 'domcontentloaded' });
  await page.waitForFunction(() => window.__bench && window.__bench.state !== 'running', null, { timeout: BENCH_TIMEOUT });
  const bench = await page.evaluate(() => window.__bench);
  expect(bench.state, bench.error).toBe('done');
  expect(bench.rows.map((r) => [r.input, r.stage])).toEqual([
    ['builtin:biped', 'param'],
    ['builtin:biped', 'param-1'],
  ]);
  for (const row of bench.rows) {
    expect(row.reason, `${row.stage} ran`).toBeUndefined();
    expect(row.triangles, `${row.stage}: triangles`).toBeGreaterThan(0);
    expect(row.seconds, `${row.stage}: seconds`).toBeGreaterThan(0);
    expect(row.trianglesPerSecond, `${row.stage}: triangles/s`).toBeGreaterThan(0);
    expect(row.roundTrip, `${row.stage}: round trip`).toBeGreaterThan(0);
    expect(row.areaWithin2, `${row.stage}: area within 2`).toBeGreaterThan(0);
    expect(row.areaWithin2).toBeLessThanOrEqual(1);
  }
  // The page prints them in the native bench's columns.
  const lines = (await page.locator('#bench-rows').textContent()).trim().split('\n');
  expect(lines[0]).toMatch(/^input\s+stage\s+triangles\s+seconds\s+triangles\/s$/);
  expect(lines[1]).toMatch(/^builtin:biped\s+param\s+\d+\s+\d+\.\d{4}\s+\d+\s+area within 2: /);
  expect(lines[3]).toMatch(/^builtin:biped\s+param-1\s+\d+\s+\d+\.\d{4}\s+\d+\s+area within 2: /);
  // Under each run, where its seconds went (the worker's phase_seconds), as shares.
  for (const [line, row] of [[lines[2], bench.rows[0]], [lines[4], bench.rows[1]]]) {
    expect(line).toMatch(/^\s+decimate \d+%, project \d+%, insert \d+%, pair relax \d+%, amse \d+%, relax \d+%, untwist \d+%, check \d+%$/);
    const shares = [...line.matchAll(/(\d+)%/g)].map((m) => Number(m[1]));
    expect(shares.reduce((a, b) => a + b, 0), `${row.stage}: the phases fit in its seconds`).toBeLessThanOrEqual(100 + shares.length);
    expect(row.phases.relax, `${row.stage}: relaxation ran`).toBeGreaterThan(0);
  }
  await expect(page.locator('#bench-status')).toHaveAttribute('data-state', 'done');
});

test('the bench page gives one row with the reason for an input it cannot segment or load', async ({ page }) => {
  // A tetrahedron with one triangle left out: it loads, but it is not a closed surface.
  const open = JSON.parse(tinyGltf({ rootName: 'Root', childName: 'Tip' }));
  open.accessors[1].count = 9;
  await page.route('**/bench-input/open.gltf', (route) => route.fulfill({ body: JSON.stringify(open), contentType: 'model/gltf+json' }));
  await page.goto('/bench.html?input=bench-input/open.gltf&input=characters/no-such-character.glb&repeats=1', { waitUntil: 'domcontentloaded' });
  await page.waitForFunction(() => window.__bench && window.__bench.state !== 'running', null, { timeout: 30_000 });
  const bench = await page.evaluate(() => window.__bench);
  expect(bench.state, bench.error).toBe('done');
  expect(bench.rows.map((r) => [r.input, r.stage])).toEqual([
    ['open.gltf', 'param'],
    ['no-such-character.glb', 'param'],
  ]);
  expect(bench.rows[0].triangles).toBe(3);
  expect(bench.rows[0].reason).toMatch(/^cannot be segmented: character 'open.gltf': /);
  expect(bench.rows[1].reason).toMatch(/^cannot be loaded: /);
  const lines = (await page.locator('#bench-rows').textContent()).trim().split('\n');
  expect(lines[1]).toMatch(/^open\.gltf\s+param\s+3\s+-\s+\(cannot be segmented: /);
});
