// Align (stages 3–4) on the page: with a pairing the core aligns, Align makes both sides' spheres
// and merges and aligns them in the worker with progress; then the figures, and a view of one pair
// of spheres with both characters' meshes and their boundaries, before and after the exact
// alignment. A pairing the core refuses is shown refused, in the page. Nothing here is timed: the
// waits only bound how long the core may take.
import { fileURLToPath } from 'node:url';
import config from './playwright.config.js';
import { applyPairs, expect, openApp, pause, screenshotPixels, segmented, state, test } from './fixtures.js';

// The alignment keeps a core busy for a minute or more; at normal priority it starves the spec
// running beside it on a two-core machine past the 45 s timeout. This browser yields instead.
test.use({
  launchOptions: { ...config.use.launchOptions, executablePath: fileURLToPath(new URL('./chromium-nice.sh', import.meta.url)) },
});

// Stage 2 on both built-ins and the alignment itself take about a minute in WASM under software
// rendering (the alignment alone some 30 s natively); the global 45 s would cut the run short.
const ALIGN_TIMEOUT = 240_000;
const PAIRS = { pairs: [['Hips', 'Hips'], ['Head', 'Head']] }; // aligns: 0 inverted, gap ~1e-14 rad

/** Records every text the Align progress line shows (a fast stage may show only briefly). */
async function recordProgress(page) {
  await page.evaluate(() => {
    const stage = document.querySelector('#align-panel .align-stage');
    window.__alignProgress = [];
    new MutationObserver(() => window.__alignProgress.push(stage.textContent)).observe(stage, {
      childList: true,
      characterData: true,
      subtree: true,
    });
  });
}

async function aligned(page) {
  await page.waitForFunction(() => ['ready', 'failed'].includes(window.__spheremorph.state().align.state), null, {
    timeout: ALIGN_TIMEOUT,
  });
  return (await state(page)).align;
}

/**
 * The pixels of the align view by the view's colours (hue of saturated pixels): A's edges
 * (orange), B's edges (sky blue), A's boundary (yellow), B's boundary (magenta), and a hash.
 */
async function alignCensus(page) {
  const { data, width, height } = await screenshotPixels(page, '#align-figure canvas');
  const out = { orange: 0, blue: 0, yellow: 0, magenta: 0, hash: 0 };
  for (let i = 0; i < width * height * 4; i += 4) {
    const [r, g, b] = [data[i] / 255, data[i + 1] / 255, data[i + 2] / 255];
    out.hash = (out.hash * 31 + data[i] + 7 * data[i + 1] + 13 * data[i + 2]) >>> 0;
    const max = Math.max(r, g, b);
    const d = max - Math.min(r, g, b);
    if (d < 0.35 || max < 0.45) continue; // grey, dark, the clear colour or the backdrop
    let h = max === r ? ((g - b) / d) % 6 : max === g ? (b - r) / d + 2 : (r - g) / d + 4;
    h = (h * 60 + 360) % 360;
    if (h >= 18 && h < 42) out.orange++;
    else if (h >= 48 && h < 64) out.yellow++;
    else if (h >= 185 && h < 210) out.blue++;
    else if (h >= 295 && h < 320) out.magenta++;
  }
  return out;
}

test('Align: progress, the figures, both meshes and their boundaries on one pair of spheres, before and after', async ({ page }) => {
  test.setTimeout(ALIGN_TIMEOUT + 60_000);
  await openApp(page);
  await pause(page);
  expect((await segmented(page, 'A')).state).toBe('ready');
  expect((await segmented(page, 'B')).state).toBe('ready');
  const button = page.locator('#align-panel .align-button');
  const status = page.locator('#align-panel .align-status');
  await expect(button).toBeEnabled();
  await expect(page.locator('#align-panel .align-alpha')).toHaveValue('0.8');
  await expect(page.locator('#align-panel .align-beta')).toHaveValue('0.2');
  await applyPairs(page, PAIRS);
  await expect(page.locator('#pair-check')).toHaveText('Valid for merging and alignment: 2 major pairs');

  await test.step('Align makes the spheres both sides lack, then merges and aligns, with progress', async () => {
    await recordProgress(page);
    await button.click();
    await expect(button).toBeDisabled();
    const result = await aligned(page);
    expect(result.state, result.reason).toBe('ready');
    const texts = await page.evaluate(() => window.__alignProgress);
    const stages = new Set(texts.map((t) => /^(.+): (\d+)%$/.exec(t)?.[1]).filter(Boolean));
    for (const stage of ['merge A', 'merge B', 'align']) expect([...stages], `progress ${JSON.stringify(texts.slice(0, 8))}`).toContain(stage);
    expect([...stages].some((s) => s.startsWith('spheres of A first')), 'the spheres of A were made first').toBe(true);
    for (const side of ['A', 'B']) expect((await state(page))[side].spheres.state).toBe('ready');
    await expect(page.locator('#align-panel .align-progress')).toBeHidden();
    await expect(button).toBeEnabled();
  });

  await test.step('the figures: major spheres, inverted after merge and alignment, boundary gap, seconds, per pair', async () => {
    const { result } = (await state(page)).align;
    expect(result).toMatchObject({ mode: 'hierarchical', alpha: 0.8, beta: 0.2, major_spheres: 2, inverted_after_merge: 0, inverted_after_alignment: 0 });
    expect(result.boundary_gap_max).toBeLessThan(1e-9);
    await expect(status).toHaveText(
      /^hierarchical \(α 0\.8, β 0\.2\) · 2 major spheres · inverted after merge: 0, after alignment: 0 · boundary gap \d\.\de-\d+ rad · \d+\.\d\d s$/,
    );
    const pairs = page.locator('#align-panel .align-pairs button');
    await expect(pairs).toHaveCount(2);
    await expect(pairs.nth(0)).toHaveText(/^Hips \/ Hips: cost \S+ · RBF max \d\.\d{3} rad$/);
    await expect(pairs.nth(1)).toHaveText(/^Head \/ Head: cost \S+ · bone-axis angle -?\d+\.\d° · RBF max \d\.\d{3} rad$/);
    await expect(pairs.nth(1)).toHaveAttribute('aria-current', 'true');
  });

  let after;
  await test.step('the view: the Head pair after the exact alignment, both meshes and the boundaries drawn', async () => {
    await expect(page.locator('#align-figure')).toBeVisible();
    expect((await state(page)).align).toMatchObject({ shown: 1, phase: 'after' });
    await expect(page.locator('#align-figure .align-caption')).toHaveText(/^Head \/ Head, after the exact alignment: boundary gap .+ rad$/);
    after = await alignCensus(page);
    const census = JSON.stringify(after);
    expect(after.orange, `A's edges (${census})`).toBeGreaterThan(200);
    expect(after.blue, `B's edges (${census})`).toBeGreaterThan(200);
    // The boundaries coincide after the exact alignment: B's loop is drawn over A's.
    expect(after.magenta, `the boundary (${census})`).toBeGreaterThan(50);
  });

  await test.step('before (rigid alignment only): another picture, both boundaries visible apart', async () => {
    await page.getByRole('radio', { name: 'before (rigid)' }).check();
    expect((await state(page)).align).toMatchObject({ shown: 1, phase: 'before' });
    await expect(page.locator('#align-figure .align-caption')).toHaveText('Head / Head, before the exact alignment (rigid only)');
    const before = await alignCensus(page);
    const census = JSON.stringify(before);
    expect(before.hash, 'the picture changed').not.toBe(after.hash);
    expect(before.orange, census).toBeGreaterThan(200);
    expect(before.blue, census).toBeGreaterThan(200);
    expect(before.yellow, `A's boundary, not yet under B's (${census})`).toBeGreaterThan(20);
    expect(before.magenta, `B's boundary (${census})`).toBeGreaterThan(20);
  });

  await test.step('picking the root pair shows it', async () => {
    await page.locator('#align-panel .align-pairs button').nth(0).click();
    expect((await state(page)).align).toMatchObject({ shown: 0, phase: 'before' });
    await expect(page.locator('#align-figure .align-caption')).toHaveText('Hips / Hips, before the exact alignment (rigid only)');
  });

  await test.step('a pairing the core refuses: the refusal in the page, the pairs kept as made', async () => {
    const refused = { pairs: [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L'], ['Hand.L', 'Tail2']] };
    await applyPairs(page, refused);
    const reason =
      "pair (Hand.L, Tail2): UpperArm.L is an ancestor of Hand.L in A's segment tree but FrontUpperLeg.L is not an " +
      "ancestor of Tail2 in B's";
    await button.click();
    const result = await aligned(page);
    expect(result).toMatchObject({ state: 'failed', reason, result: null });
    await expect(status).toHaveText(`alignment failed: ${reason}`);
    await expect(page.locator('#pair-check')).toHaveText(`Refused for merging and alignment: ${reason}`);
    await expect(page.locator('#pairs-list li[data-a="Hand.L"][data-b="Tail2"]')).toHaveClass(/refused/);
    await expect(page.locator('#align-figure')).toBeHidden();
    const s = await state(page);
    expect(s.pairs).toEqual(refused.pairs);
    for (const side of ['A', 'B']) expect(s[side].spheres.state, 'the spheres stay').toBe('ready');
    await expect(button).toBeEnabled();
    await expect(page.locator('#errors .error')).toHaveCount(0);
  });

  await test.step('re-run with another α: the new result replaces the last', async () => {
    await applyPairs(page, PAIRS);
    await page.locator('#align-panel .align-alpha').fill('0.5');
    await button.click();
    const result = await aligned(page);
    expect(result.state, result.reason).toBe('ready');
    expect(result.result).toMatchObject({ alpha: 0.5, beta: 0.2, major_spheres: 2, inverted_after_alignment: 0 });
    await expect(status).toHaveText(/^hierarchical \(α 0\.5, β 0\.2\) · 2 major spheres/);
    await expect(page.locator('#align-figure')).toBeVisible();
    await expect(page.locator('#pair-check')).toHaveText('Valid for merging and alignment: 2 major pairs');
  });

  await test.step('α out of range is refused before the core is asked', async () => {
    await page.locator('#align-panel .align-alpha').fill('-1');
    await button.click();
    await expect(status).toHaveText('alignment failed: align-panel: α must be a number >= 0, not "-1"');
  });
});
