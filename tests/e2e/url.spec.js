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
