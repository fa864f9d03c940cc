// The default pair (A = builtin:biped, B = builtin:quadruped) loads and renders side by side.
import { expect, openApp, renderedPixels, state, test } from './fixtures.js';

test('the default pair renders both characters with their joint trees', async ({ page }) => {
  await openApp(page);
  const s = await state(page);
  expect(s.A.source).toBe('builtin:biped');
  expect(s.B.source).toBe('builtin:quadruped');
  await expect(page.locator('#core-status')).toHaveText('core: ready');

  // Both halves of a real screenshot hold the characters: many pixels differ from the clear colour.
  const pixels = await renderedPixels(page);
  expect(pixels.left, 'character A drawn in the left third').toBeGreaterThan(pixels.total * 0.01);
  expect(pixels.right, 'character B drawn in the right third').toBeGreaterThan(pixels.total * 0.01);

  // Each side lists its joints (one tree entry per joint) and a summary; the roots are paired.
  await expect(page.locator('#side-A .joint-tree li')).toHaveCount(s.A.joints.length);
  await expect(page.locator('#side-B .joint-tree li')).toHaveCount(s.B.joints.length);
  await expect(page.locator('#side-A .summary')).toContainText('joints');
  await expect(page.locator('#side-A .source-label')).toHaveText('built-in: Biped');
  expect(s.pairs.length).toBe(1);
  await expect(page.locator('#pairs-list li')).toHaveCount(1);
  await expect(page.locator('#pairs-list li').first()).toContainText('Hips ↔ Hips (root segments)');
  await expect(page.locator('#errors .error')).toHaveCount(0);

  // Each side plays a clip chosen in its selector (the page starts paused for reduced motion).
  expect(s.A.clip).toBe(0);
  await expect(page.locator('#side-B .clip-select option')).toHaveCount(s.B.clips.length + 1);
  const bones = (side) => page.evaluate((x) => window.__spheremorph.bonesScreenPositions(x).map((b) => [b.x, b.y]), side);
  const moved = (p, q) => p.some(([x, y], i) => Math.hypot(x - q[i][0], y - q[i][1]) > 0.5);
  await page.getByRole('button', { name: 'Play' }).click();
  const startA = await bones('A');
  const startB = await bones('B');
  await expect.poll(async () => moved(startA, await bones('A')), { message: 'A moves' }).toBe(true);
  await expect.poll(async () => moved(startB, await bones('B')), { message: 'B moves' }).toBe(true);
  await page.getByRole('button', { name: 'Pause' }).click();

  // The setup is in the link.
  const hash = decodeURIComponent(new URL(page.url()).hash);
  expect(hash).toContain('a=builtin:biped');
  expect(hash).toContain('b=builtin:quadruped');
  expect(hash).toContain(JSON.stringify({ pairs: s.pairs }));
});
