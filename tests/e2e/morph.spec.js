// Morph (stages 3–5 and §8.1) on the page: on the default pair paired by roots and heads, Morph
// shows one progress bar per stage and then plays the morph. Its picture at u = 1 is A's side
// drawn alone with A's own materials, at u = 0 B itself drawn alone in its placement (small pixel
// difference), at u = ½ unlike both. Saved and opened again, the morph plays the same. Nothing here
// is timed: the waits only bound how long the core may take.
import { execFileSync } from 'node:child_process';
import fs, { mkdtempSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { tmpdir } from 'node:os';
import path from 'node:path';
import config from './playwright.config.js';
import { applyPairs, corpusDir, expect, openApp, pause, screenshotPixels, segmented, state, test } from './fixtures.js';

// As align.spec.js: the core is busy for a minute; this browser yields to the spec beside it.
test.use({
  launchOptions: { ...config.use.launchOptions, executablePath: fileURLToPath(new URL('./chromium-nice.sh', import.meta.url)) },
});

const MORPH_TIMEOUT = 300_000;
const CORPUS = corpusDir(fs, path);
const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const PAIRS = { pairs: [['Hips', 'Hips'], ['Head', 'Head']] };
const CLEAR = [0x1d, 0x24, 0x30];

/** Sets the shape ratio by its slider (the texture ratio follows it) and waits for the view. */
async function setShape(page, u) {
  await page.locator('#morph-panel .morph-shape').fill(String(u));
  await expect.poll(async () => (await state(page)).morph.shape).toBe(u);
  expect((await state(page)).morph.texture).toBe(u);
}

/** Chooses what the morph view shows: 'morph', 'A' or 'B'. */
async function setShown(page, what) {
  await page.locator('#morph-panel .morph-shown').selectOption(what);
  await expect.poll(async () => (await state(page)).morph.shown).toBe(what);
}

/**
 * How two screenshots of the view differ: the fraction of pixels whose colour differs by more than
 * 40 (sum over RGB), of the pixels either picture draws (not the clear colour).
 */
function difference(p, q) {
  let drawn = 0;
  let differ = 0;
  for (let i = 0; i < p.data.length; i += 4) {
    const isClear = (d) => Math.abs(d[i] - CLEAR[0]) + Math.abs(d[i + 1] - CLEAR[1]) + Math.abs(d[i + 2] - CLEAR[2]) < 12;
    if (isClear(p.data) && isClear(q.data)) continue;
    drawn++;
    const d = Math.abs(p.data[i] - q.data[i]) + Math.abs(p.data[i + 1] - q.data[i + 1]) + Math.abs(p.data[i + 2] - q.data[i + 2]);
    if (d > 40) differ++;
  }
  return { drawn, fraction: drawn ? differ / drawn : 0 };
}

test('Morph: a progress bar per stage, then the morph plays; u = 1 is A, u = 0 is B, ½ neither; saved and opened again it plays the same', async ({ page }) => {
  test.setTimeout(MORPH_TIMEOUT + 90_000);
  await openApp(page);
  await pause(page);
  expect((await segmented(page, 'A')).state).toBe('ready');
  expect((await segmented(page, 'B')).state).toBe('ready');
  await applyPairs(page, PAIRS);
  const panel = page.locator('#morph-panel');
  const button = panel.locator('.morph-button');
  await expect(button).toBeEnabled();

  await test.step('Morph: one bar per stage while the worker runs the pipeline', async () => {
    await page.evaluate(() => {
      window.__morphStages = new Set();
      const list = document.querySelector('#morph-panel .morph-stages');
      new MutationObserver(() => {
        for (const row of list.querySelectorAll('li[data-state="running"], li[data-state="done"]')) window.__morphStages.add(row.dataset.stage);
      }).observe(list, { subtree: true, attributes: true, childList: true });
    });
    await button.click();
    await expect(panel.locator('.morph-stages li')).toHaveCount(11); // simplified: the page's default
    await expect(panel.locator('.morph-stages progress')).toHaveCount(11);
    await page.waitForFunction(() => ['ready', 'failed'].includes(window.__spheremorph.state().morph.state), null, { timeout: MORPH_TIMEOUT });
    const { morph } = await state(page);
    expect(morph.state, morph.reason).toBe('ready');
    const seen = await page.evaluate(() => [...window.__morphStages]);
    for (const stage of ['spheres of A', 'spheres of B', 'merge A', 'merge B', 'align', 'relax', 'remesh', 'simplify', 'measure', 'write']) {
      expect(seen, `stage ${stage} showed progress`).toContain(stage);
    }
    await expect(panel.locator('.morph-stages')).toBeHidden();
    await expect(panel.locator('.morph-status')).toHaveText(/^hierarchical · common mesh \d+ triangles \(simplified from \d+\) · Hausdorff A /);
    expect(morph.figures).toMatchObject({ closed: true, manifold: true, genus: 0, pieces: 1, inverted: 0, major_spheres: 2 });
    expect(morph.figures.hausdorff_a).toBeLessThanOrEqual(0.002);
    expect(morph.figures.hausdorff_b).toBeLessThanOrEqual(0.002);
    expect(morph.viewShown).toBe(true);
    await expect(panel.locator('.morph-controls')).toBeVisible();
  });

  let half;
  await test.step('u = 1 matches A alone, u = 0 matches B alone, u = ½ differs from both', async () => {
    await setShape(page, 1);
    const morphA = await screenshotPixels(page);
    await setShown(page, 'A');
    const aloneA = await screenshotPixels(page);
    await setShown(page, 'morph');
    await setShape(page, 0);
    const morphB = await screenshotPixels(page);
    await setShown(page, 'B');
    const aloneB = await screenshotPixels(page);
    await setShown(page, 'morph');
    await setShape(page, 0.5);
    half = await screenshotPixels(page);

    const atA = difference(morphA, aloneA);
    const atB = difference(morphB, aloneB);
    expect(atA.drawn, 'A is drawn').toBeGreaterThan(2000);
    expect(atB.drawn, 'B is drawn').toBeGreaterThan(2000);
    expect(atA.fraction, `u = 1 against A alone (${JSON.stringify(atA)})`).toBeLessThan(0.01);
    expect(atB.fraction, `u = 0 against B alone (${JSON.stringify(atB)})`).toBeLessThan(0.02);
    const fromA = difference(half, aloneA);
    const fromB = difference(half, aloneB);
    expect(fromA.fraction, `u = ½ against A (${JSON.stringify(fromA)})`).toBeGreaterThan(0.2);
    expect(fromB.fraction, `u = ½ against B (${JSON.stringify(fromB)})`).toBeGreaterThan(0.2);
  });

  await test.step('the checkerboard shows both UV layouts instead of the textures; the scale of B changes B', async () => {
    await panel.locator('.morph-checker').check();
    const checks = await screenshotPixels(page);
    expect(difference(checks, half).fraction, 'the checkerboard is another picture').toBeGreaterThan(0.2);
    await panel.locator('.morph-checker').uncheck();
    expect(difference(await screenshotPixels(page), half).fraction, 'and back').toBeLessThan(0.002);
    await setShown(page, 'B');
    const before = await screenshotPixels(page);
    await panel.locator('.morph-scale').fill('1.5');
    await panel.locator('.morph-scale').press('Enter');
    const larger = await screenshotPixels(page);
    const drawn = (p) => difference(p, { data: p.data.map((v, i) => (i % 4 === 3 ? 255 : CLEAR[i % 4])) }).drawn;
    expect(drawn(larger), 'B drawn larger').toBeGreaterThan(1.5 * drawn(before));
    await panel.locator('.morph-scale').fill('1');
    await panel.locator('.morph-scale').press('Enter');
    await setShown(page, 'morph');
  });

  await test.step('it plays: both walk, phase-matched, and the sweep moves u', async () => {
    await page.getByRole('button', { name: 'Play' }).click();
    const phase0 = (await state(page)).morph.phase;
    await expect.poll(async () => (await state(page)).morph.phase, { message: 'the phase advances' }).not.toBe(phase0);
    await panel.locator('.morph-auto').check();
    await expect.poll(async () => (await state(page)).morph.shape, { message: 'the sweep moves u' }).not.toBe(0.5);
    await panel.locator('.morph-auto').uncheck();
    await expect.poll(async () => (await state(page)).morph.frameMs).toBeGreaterThan(0);
    await expect(panel.locator('.morph-frame')).toHaveText(/^JavaScript per frame: \d+\.\d{3} ms/);
    await pause(page);
    await setShape(page, 0.5);
  });

  await test.step('Save .glb, then Open it: the same morph plays, the same picture at u = ½', async () => {
    const download = page.waitForEvent('download');
    await panel.getByRole('button', { name: 'Save .glb' }).click();
    const file = path.join(mkdtempSync(path.join(tmpdir(), 'spheremorph-e2e-')), (await download).suggestedFilename());
    await (await download).saveAs(file);
    expect(file).toMatch(/\.morph\.glb$/);
    await panel.locator('.morph-file').setInputFiles(file);
    await expect.poll(async () => (await state(page)).morph.name).toBe(path.basename(file));
    const { morph } = await state(page);
    expect(morph).toMatchObject({ state: 'ready', figures: null, viewShown: true, shape: 0.5, phase: 0 });
    await expect(panel.locator('.morph-status')).toHaveText(/\.morph\.glb: a morph of \d+ common triangles$/);
    const again = difference(half, await screenshotPixels(page));
    expect(again.fraction, `opened again at u = ½ (${JSON.stringify(again)})`).toBeLessThan(0.002);
  });

  await test.step('a character loaded meanwhile is shown; the morph stays, a click away', async () => {
    await page.locator('#side-B .builtin-select').selectOption('hexapod');
    await expect.poll(async () => (await state(page)).B.source).toBe('builtin:hexapod');
    expect((await state(page)).morph).toMatchObject({ state: 'ready', viewShown: false });
    await expect(panel.locator('.morph-show')).not.toBeChecked();
    await panel.locator('.morph-show').check();
    expect((await state(page)).morph.viewShown).toBe(true);
  });

  await test.step('a file that is not a morph: the reason, and the morph keeps playing', async () => {
    const dir = mkdtempSync(path.join(tmpdir(), 'spheremorph-e2e-'));
    const bad = path.join(dir, 'plain.glb');
    writeFileSync(bad, 'not a glb at all');
    await panel.locator('.morph-file').setInputFiles(bad);
    await expect(panel.locator('.morph-status')).toHaveText(/^morph failed: .*plain\.glb/);
    expect((await state(page)).morph.state).toBe('ready');
    await expect(panel.locator('.morph-controls')).toBeVisible();
    // The page says so in its error area too; that is the only error expected.
    await expect(page.locator('#errors .error')).toHaveCount(1);
  });
});

/**
 * The box [x0, y0, x1, y1] of the pixels a screenshot draws (not the clear colour): the rows and
 * columns with at least 4 such pixels, inside a 3-pixel frame (the element's edge).
 */
function drawnBox({ data, width, height }) {
  const rows = new Array(height).fill(0);
  const columns = new Array(width).fill(0);
  for (let y = 3; y < height - 3; y++) {
    for (let x = 3; x < width - 3; x++) {
      const i = 4 * (y * width + x);
      if (Math.abs(data[i] - CLEAR[0]) + Math.abs(data[i + 1] - CLEAR[1]) + Math.abs(data[i + 2] - CLEAR[2]) < 24) continue;
      rows[y]++;
      columns[x]++;
    }
  }
  const first = (counts) => counts.findIndex((n) => n >= 4);
  const last = (counts) => counts.length - 1 - [...counts].reverse().findIndex((n) => n >= 4);
  return [first(columns), first(rows), last(columns), last(rows)];
}

test('a morph opened from a file whose bind space is not its scene (Z-up Cesium Man): B stands where A stands', async ({ page }) => {
  test.skip(!CORPUS, 'the shared character corpus (../shared/characters or $SPHEREMORPH_CHARACTERS) is absent');
  test.setTimeout(240_000);
  // The command line makes the morph (natively, about a minute); the page only plays it.
  const file = path.join(mkdtempSync(path.join(tmpdir(), 'spheremorph-e2e-')), 'cesium_man-biped.morph.glb');
  execFileSync(path.join(repo, 'build/native/spheremorph'), ['morph', path.join(CORPUS, 'cesium_man.glb'), 'builtin:biped', '--pairs',
    path.join(repo, 'tests/pairs/cesium_man-biped.json'), '--simplify', '-o', file], { stdio: 'ignore', timeout: 200_000 });
  await openApp(page);
  await pause(page);
  const panel = page.locator('#morph-panel');
  await panel.locator('.morph-file').setInputFiles(file);
  await expect.poll(async () => (await state(page)).morph.name, { timeout: 60_000 }).toBe(path.basename(file));
  await setShown(page, 'A');
  const a = drawnBox(await screenshotPixels(page));
  await setShown(page, 'B');
  const b = drawnBox(await screenshotPixels(page));
  const height = (q) => q[3] - q[1];
  const overlap = Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0])) * Math.max(0, Math.min(a[3], b[3]) - Math.max(a[1], b[1]));
  const area = (q) => (q[2] - q[0]) * (q[3] - q[1]);
  const boxes = JSON.stringify({ a, b });
  expect(height(a), `A is drawn (${boxes})`).toBeGreaterThan(50);
  // Two upright bipeds of about one size, paired joint for joint: B placed on A, not beside it, not lying down.
  expect(Math.abs(height(b) / height(a) - 1), `heights (${boxes})`).toBeLessThan(0.25);
  expect(overlap / Math.min(area(a), area(b)), `overlap (${boxes})`).toBeGreaterThan(0.6);
  expect(Math.abs((a[1] + a[3]) / 2 - (b[1] + b[3]) / 2) / height(a), `centres (${boxes})`).toBeLessThan(0.15);
});
