// The link forms: the hash (#a=&b=&pairs=) and the query (?a=&b=), and the built-in selectors.
import { expect, openApp, renderedPixels, settle, state, test } from './fixtures.js';

test('the hash chooses the characters; a built-in selector replaces one side', async ({ page }) => {
  await openApp(page, '#a=builtin:hexapod&b=builtin:biped');
  let s = await state(page);
  expect(s.A.source).toBe('builtin:hexapod');
  expect(s.B.source).toBe('builtin:biped');
  await expect(page.locator('#side-A .builtin-select')).toHaveValue('hexapod');

  await page.locator('#side-B .builtin-select').selectOption('quadruped');
  await expect.poll(async () => (await state(page)).B.source).toBe('builtin:quadruped');
  await settle(page);
  s = await state(page);
  expect(s.A.source).toBe('builtin:hexapod');
  expect(s.pairs).toHaveLength(1); // the new roots
  expect(s.B.joints).toContain(s.pairs[0][1]);
  expect(decodeURIComponent(new URL(page.url()).hash)).toContain('b=builtin:quadruped');
  const pixels = await renderedPixels(page);
  expect(pixels.left).toBeGreaterThan(pixels.total * 0.01);
  expect(pixels.right).toBeGreaterThan(pixels.total * 0.01);

  // Editing the hash in place (a pasted link) applies it too.
  await page.evaluate(() => (window.location.hash = '#a=builtin:biped&b=builtin:hexapod'));
  await expect.poll(async () => (await state(page)).A.source).toBe('builtin:biped');
  await expect.poll(async () => (await state(page)).B.source).toBe('builtin:hexapod');
  await settle(page);
  await expect(page.locator('#side-B .source-label')).toHaveText('built-in: Hexapod');
});

test('the query form ?a=&b= takes relative URLs; pairs naming missing joints are dropped with a message', async ({ page }) => {
  const pairs = encodeURIComponent(JSON.stringify({ pairs: [['no such joint', 'nor this']] }));
  await openApp(page, `?a=characters/quadruped.glb&b=builtin:hexapod#pairs=${pairs}`);
  const s = await state(page);
  expect(s.A.source).toBe('characters/quadruped.glb');
  expect(s.A.name).toBe('quadruped.glb');
  expect(s.B.source).toBe('builtin:hexapod');
  await expect(page.locator('#side-A .source-label')).toHaveText('URL: characters/quadruped.glb');
  await expect(page.locator('#errors .error')).toContainText('no such joint');
  expect(s.pairs.length).toBe(1);
});

test('the link carries the Align and Morph settings that differ from their defaults', async ({ page }) => {
  await openApp(page, '#a=builtin:biped&b=builtin:quadruped&alpha=0.6&piecewise=1&simplify=0');
  await expect(page.locator('.align-alpha')).toHaveValue('0.6');
  await expect(page.locator('.align-beta')).toHaveValue('0.2');
  await expect(page.locator('.align-piecewise')).toBeChecked();
  await expect(page.locator('.morph-simplify')).not.toBeChecked();

  // A setting changed by hand goes into the hash; one set back to its default leaves it.
  await page.locator('.align-beta').fill('0.35');
  await page.locator('.align-beta').dispatchEvent('change');
  await expect.poll(() => new URL(page.url()).hash).toContain('beta=0.35');
  let hash = new URL(page.url()).hash;
  expect(hash).toContain('alpha=0.6');
  expect(hash).toContain('piecewise=1');
  expect(hash).toContain('simplify=0');
  await page.locator('.align-alpha').fill('0.8');
  await page.locator('.align-alpha').dispatchEvent('change');
  await page.locator('.morph-simplify').check();
  await expect.poll(() => new URL(page.url()).hash).not.toContain('simplify');
  hash = new URL(page.url()).hash;
  expect(hash).not.toContain('alpha');
  expect(hash).toContain('beta=0.35');

  // The link reproduces them on a fresh page; an unreadable one is said and left at its default.
  await page.goto('about:blank');
  await openApp(page, `${hash}&alpha=much`);
  await expect(page.locator('.align-beta')).toHaveValue('0.35');
  await expect(page.locator('.align-alpha')).toHaveValue('0.8');
  await expect(page.locator('.align-piecewise')).toBeChecked();
  await expect(page.locator('#errors .error')).toContainText('alpha in the link must be a number');
});
