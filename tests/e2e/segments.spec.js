// Segments: the core segments each character after it loads (in the worker); the page shows them
// as a coloured overlay on the character's own bones, lists them in a segment tree, names the
// segment under the pointer, and lets only joints that own a segment be paired.
import fs from 'node:fs';
import path from 'node:path';
import { corpusDir, expect, hueCount, openApp, pause, renderedPixels, segmented, state, test } from './fixtures.js';

const CORPUS = corpusDir(fs, path);

/** The overlay and the textured mesh have the same posed world bounds (to `tolerance` scene units). */
async function expectOverlayOnCharacter(page, side, tolerance = 1e-3) {
  const bounds = await page.evaluate((s) => window.__spheremorph.overlayBounds(s), side);
  expect(bounds, `${side} has an overlay`).not.toBeNull();
  const gap = Math.max(...[0, 1].flatMap((k) => bounds.overlay[k].map((v, i) => Math.abs(v - bounds.textured[k][i]))));
  expect(gap, `${side}: the overlay's bounds match the textured mesh's (${JSON.stringify(bounds)})`).toBeLessThan(tolerance);
}

test('the default pair is segmented: trees, overlay toggle, hover labels, highlight', async ({ page }) => {
  // Six steps on both characters: about 20 s alone, but 47 s once in CI beside align.spec.js's
  // WASM work on the other worker, past the default 45 s. A time budget, not a figure tested.
  test.setTimeout(90_000);
  await openApp(page);
  await pause(page);
  const A = await segmented(page, 'A');
  const B = await segmented(page, 'B');
  expect(A.state).toBe('ready');
  expect(B.state).toBe('ready');
  await expect(page.locator('#side-A .segment-tree li')).toHaveCount(21);
  await expect(page.locator('#side-B .segment-tree li')).toHaveCount(25);
  await expect(page.locator('#side-B .segment-status')).toContainText('25 segments');
  await expect(page.locator('#side-B .joint-tree li.no-segment')).toHaveCount(0); // every built-in joint owns one

  await test.step('the segment tree is indented by parent joint, with swatches and triangle counts', async () => {
    await page.locator('#side-B .tab[data-tab="segments"]').click();
    const tree = page.locator('#side-B .segment-tree');
    await expect(tree).toBeVisible();
    await expect(page.locator('#side-B .joint-tree')).toBeHidden();
    const entries = await tree.locator('li').evaluateAll((items) =>
      items.map((li) => ({
        joint: li.querySelector('.joint-name').textContent,
        parent: li.dataset.parent ?? null,
        level: Number(li.getAttribute('aria-level')),
        triangles: Number(li.querySelector('.triangle-count').textContent),
        swatch: getComputedStyle(li.querySelector('.swatch')).backgroundColor,
      })),
    );
    const byJoint = new Map(entries.map((e) => [e.joint, e]));
    expect(byJoint.get('Hips')).toMatchObject({ parent: null, level: 1 });
    expect(byJoint.get('Spine1')).toMatchObject({ parent: 'Hips', level: 2 });
    for (const e of entries) {
      if (e.parent) expect(e.level, `${e.joint} is one deeper than ${e.parent}`).toBe(byJoint.get(e.parent).level + 1);
      expect(e.triangles).toBeGreaterThan(0);
    }
    expect(new Set(entries.map((e) => e.swatch)).size, 'each segment has its own colour').toBe(entries.length);
  });

  await test.step('the toggle shows the segment overlay instead of the textured mesh', async () => {
    const before = await hueCount(page, 'right');
    const pixelsBefore = await renderedPixels(page);
    await page.getByRole('button', { name: 'Segments', exact: true }).click();
    await expect(page.locator('#segments-toggle')).toHaveAttribute('aria-pressed', 'true');
    expect((await state(page)).B.segments.shown).toBe(true);
    await expect.poll(async () => (await hueCount(page, 'right')).hash).not.toBe(before.hash);
    const after = await hueCount(page, 'right');
    expect(after.hues, `many hues with segments (${after.hues}) vs textured (${before.hues})`).toBeGreaterThanOrEqual(6);
    expect(after.hues).toBeGreaterThan(before.hues);
    const pixelsAfter = await renderedPixels(page);
    expect(pixelsAfter.right).toBeGreaterThan(pixelsBefore.right * 0.8); // the same character, in other colours
    await expectOverlayOnCharacter(page, 'A');
    await expectOverlayOnCharacter(page, 'B');
  });

  await test.step('hovering the overlay names the segment\'s joint', async () => {
    const points = await page.evaluate(() => window.__spheremorph.segmentScreenPoints('B'));
    expect(points.length).toBeGreaterThan(10);
    const label = page.locator('#segment-label');
    for (const p of [points[0], points[Math.floor(points.length / 2)]]) {
      await page.mouse.move(p.x, p.y);
      await expect(label).toBeVisible();
      await expect(label).toHaveText(p.joint);
      await expect(page.locator(`#side-B .segment-tree li[data-joint="${p.joint}"]`)).toHaveClass(/hovered/);
    }
    await page.mouse.move(5, 5);
    await expect(label).toBeHidden();
  });

  await test.step('the overlay animates with the character', async () => {
    await page.getByRole('button', { name: 'Play' }).click();
    await page.waitForTimeout(700);
    await pause(page);
    await expectOverlayOnCharacter(page, 'B');
  });

  await test.step('hovering or clicking a segment entry highlights it (even with the toggle off)', async () => {
    await page.getByRole('button', { name: 'Segments', exact: true }).click();
    expect((await state(page)).B.segments.shown).toBe(false);
    const entry = page.locator('#side-B .segment-tree li[data-joint="Tail1"]');
    const index = Number(await entry.getAttribute('data-segment'));
    const plain = await hueCount(page, 'right');
    await entry.hover();
    await expect.poll(async () => (await state(page)).B.segments.highlighted).toBe(index);
    expect((await state(page)).B.segments.shown).toBe(true);
    await expect(entry).toHaveClass(/highlighted/);
    await expect.poll(async () => (await hueCount(page, 'right')).hash).not.toBe(plain.hash);
    await page.mouse.move(5, 5);
    await expect.poll(async () => (await state(page)).B.segments.shown).toBe(false);
    await entry.click();
    await page.mouse.move(5, 5);
    expect((await state(page)).B.segments).toMatchObject({ highlighted: index, shown: true });
    await entry.click(); // unpinned (the pointer still previews it)
    await page.mouse.move(5, 5);
    await expect.poll(async () => (await state(page)).B.segments.highlighted).toBe(-1);
    expect((await state(page)).B.segments.shown).toBe(false);
  });
  expect((await state(page)).errors).toEqual([]);
});

test('with the corpus: joints without a segment cannot be paired; a character that cannot be segmented still works', async ({ page }) => {
  test.skip(!CORPUS, 'the shared character corpus (../shared/characters or $SPHEREMORPH_CHARACTERS) is absent');
  await openApp(page);
  await pause(page);

  await test.step('fox.glb in B: segmented, joints owning no segment look disabled', async () => {
    await page.locator('#side-B .file-input').setInputFiles(path.join(CORPUS, 'fox.glb'));
    await expect.poll(async () => (await state(page)).B.name).toBe('fox.glb');
    const B = await segmented(page, 'B');
    expect(B.state).toBe('ready');
    await expect(page.locator('#side-B .segment-tree li')).toHaveCount(B.joints.length);
    const disabled = page.locator('#side-B .joint-tree li.no-segment');
    expect(await disabled.count()).toBeGreaterThan(0);
    await expect(disabled.first()).toHaveAttribute('aria-disabled', 'true');
    await expectOverlayOnCharacter(page, 'B');
  });

  await test.step('clicking a joint that owns no segment does not select it and says why', async () => {
    const entry = page.locator('#side-B .joint-tree li.no-segment', { hasText: 'b_Root_00' });
    await entry.click({ force: true }); // aria-disabled: Playwright would wait for it to be enabled
    const s = await state(page);
    expect(s.B.selected).toBeNull();
    await expect(page.locator('#side-B .joint-tree li[aria-selected="true"]')).toHaveCount(0);
    const notice = page.locator('#pair-notice');
    await expect(notice).toContainText('b_Root_00 owns no segment');
    await expect(notice).toContainText("counted in b_Hip_01's segment");
    // A joint that owns one still selects and pairs as before.
    await page.locator('#side-A .joint-tree li').nth(2).click();
    await page.locator('#side-B .joint-tree li', { hasText: 'b_Spine01_02' }).click();
    await expect.poll(async () => (await state(page)).pairs.length).toBe(2);
    await expect(notice).toBeEmpty();
  });

  await test.step('the root pair is the root segments\' joints, not the main root that owns none', async () => {
    const s = await state(page);
    expect(s.pairs[0]).toEqual(['Hips', 'b_Hip_01']); // fox's main root _rootJoint is contracted into b_Hip_01
    expect(s.B.segments.joints[0]).toBe('b_Hip_01');
    await expect(page.locator('#pairs-list li').first()).toContainText('Hips ↔ b_Hip_01 (root segments)');
    await expect(page.locator('#pair-check')).toHaveText('Valid for merging and alignment: 2 major pairs');
  });

  await test.step('a link made with the main roots paired (an older page) maps them to the root pair', async () => {
    const pairs = { pairs: [['Hips', '_rootJoint'], ['Head', 'b_Head_05']] };
    await page.evaluate((p) => (window.location.hash = `#a=builtin:biped&b=local:fox.glb&pairs=${encodeURIComponent(JSON.stringify(p))}`), pairs);
    await expect.poll(async () => (await state(page)).pairs).toEqual([['Hips', 'b_Hip_01'], ['Head', 'b_Head_05']]);
    expect((await state(page)).errors, 'the old root pair is not reported as dropped').toEqual([]);
    await expect(page.locator('#pair-check')).toHaveText('Valid for merging and alignment: 2 major pairs');
  });

  await test.step('suggested pairs are fitted to the segment trees: the root segments first, accepted', async () => {
    await page.getByRole('button', { name: 'Suggest pairs' }).click();
    await expect.poll(async () => (await state(page)).pairs.length).toBeGreaterThan(2);
    const s = await state(page);
    const [root, ...rest] = s.pairs;
    expect(root).toEqual(['Hips', 'b_Hip_01']);
    for (const [, b] of rest) expect(s.B.segments.joints).toContain(b);
    await expect(page.locator('#pair-check')).toHaveText(`Valid for merging and alignment: ${s.pairs.length} major pairs`);
    await expect(page.locator('#errors .error')).toHaveCount(0);
  });

  await test.step('cesium_man.glb in A: the overlay sits on a mesh whose node is rotated', async () => {
    await page.locator('#side-A .file-input').setInputFiles(path.join(CORPUS, 'cesium_man.glb'));
    await expect.poll(async () => (await state(page)).A.name).toBe('cesium_man.glb');
    expect((await segmented(page, 'A')).state).toBe('ready');
    await expectOverlayOnCharacter(page, 'A');
  });

  await test.step('spider.glb in B: "segments unavailable" with the reason; the page still works', async () => {
    await page.locator('#side-B .file-input').setInputFiles(path.join(CORPUS, 'spider.glb'));
    await expect.poll(async () => (await state(page)).B.name).toBe('spider.glb');
    const B = await segmented(page, 'B');
    expect(B.state).toBe('failed');
    const status = page.locator('#side-B .segment-status');
    await expect(status).toContainText('segments unavailable');
    await expect(status).toContainText('separate pieces');
    await expect(status).toContainText('not restricted');
    await expect(page.locator('#side-B .tab[data-tab="segments"]')).toBeDisabled();
    await expect(page.locator('#side-B .joint-tree li.no-segment')).toHaveCount(0);
    expect((await state(page)).errors, 'a failed segmentation is not a failed load').toEqual([]);
    const pixels = await renderedPixels(page);
    expect(pixels.right).toBeGreaterThan(pixels.total * 0.005);
    // Pairing on B is not restricted: a tree click selects and pairs.
    await page.locator('#side-A .joint-tree li').nth(3).click();
    await page.locator('#side-B .joint-tree li').nth(3).click();
    await expect.poll(async () => (await state(page)).pairs.length).toBe(2);
    // The toggle leaves B textured (it has no overlay) and still colours A.
    await page.getByRole('button', { name: 'Segments', exact: true }).click();
    const s = await state(page);
    expect(s.A.segments.shown).toBe(true);
    expect(s.B.segments.shown).toBe(false);
  });
});
