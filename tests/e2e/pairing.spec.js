// Selecting bones by clicking them in the 3D view or the joint trees, making pairs, sharing them
// by link, removing them, and asking the core for suggestions.
import { clickableBone, expect, openApp, pause, settle, state, test } from './fixtures.js';

const pairsInHash = (page) => {
  const text = new URLSearchParams(new URL(page.url()).hash.slice(1)).get('pairs');
  return text ? JSON.parse(text).pairs : null;
};
const pairItem = (page, a, b) => page.locator('#pairs-list li', { hasText: a }).filter({ hasText: b });

test('clicking bones selects them and makes a pair that is coloured, linked, restored and removable', async ({ page }) => {
  await openApp(page);
  await pause(page);
  const a = await clickableBone(page, 'A');
  const b = await clickableBone(page, 'B');
  const selectedA = page.locator('#side-A .joint-tree li[aria-selected="true"]');

  await test.step('a click on a bone selects it in the tree; a second click deselects it', async () => {
    await page.mouse.click(a.x, a.y);
    await expect(selectedA).toHaveCount(1);
    await expect(selectedA).toHaveText(a.name);
    expect((await state(page)).A.selected).toBe(a.name);
    await page.mouse.click(a.x, a.y);
    await expect(selectedA).toHaveCount(0);
  });

  await test.step('a bone on A then a bone on B make a pair, listed and in the link', async () => {
    await page.mouse.click(a.x, a.y);
    await expect(selectedA).toHaveCount(1);
    await page.mouse.click(b.x, b.y);
    await expect(pairItem(page, a.name, b.name)).toHaveCount(1);
    await expect(selectedA).toHaveCount(0);
    expect((await state(page)).pairs).toContainEqual([a.name, b.name]);
    expect(pairsInHash(page)).toContainEqual([a.name, b.name]);
  });

  await test.step('both bones are marked in the same colour as the pair', async () => {
    const entryA = page.locator(`#side-A .joint-tree li[data-joint="${a.joint}"]`);
    const entryB = page.locator(`#side-B .joint-tree li[data-joint="${b.joint}"]`);
    await expect(entryA).toHaveClass(/paired/);
    await expect(entryB).toHaveClass(/paired/);
    const colour = (l) => l.evaluate((e) => e.style.getPropertyValue('--pair-colour'));
    expect(await colour(entryA)).toBe(await colour(entryB));
    expect(await colour(entryA)).toBe(await colour(pairItem(page, a.name, b.name)));
  });

  await test.step('reloading the link restores the pair', async () => {
    await page.reload({ waitUntil: 'domcontentloaded' });
    await settle(page);
    await expect(pairItem(page, a.name, b.name)).toHaveCount(1);
    expect((await state(page)).pairs).toContainEqual([a.name, b.name]);
    await expect(page.locator(`#side-A .joint-tree li[data-joint="${a.joint}"]`)).toHaveClass(/paired/);
  });

  await test.step('removing the pair', async () => {
    await pairItem(page, a.name, b.name).getByRole('button', { name: /Remove/ }).click();
    await expect(page.locator('#pairs-list li')).toHaveCount(1);
    expect((await state(page)).pairs).not.toContainEqual([a.name, b.name]);
    expect(pairsInHash(page)).not.toContainEqual([a.name, b.name]);
    await expect(page.locator(`#side-A .joint-tree li[data-joint="${a.joint}"]`)).not.toHaveClass(/paired/);
  });
});

test('joints picked in the trees pair too; "Suggest pairs" adds the pairs the core proposes', async ({ page }) => {
  await openApp(page);
  await page.locator('#side-A .joint-tree li').nth(2).click();
  await page.locator('#side-B .joint-tree li').nth(2).click();
  await expect(page.locator('#pairs-list li')).toHaveCount(2);
  await expect(page.locator('#side-A .joint-tree li').nth(2)).toHaveClass(/paired/);
  await expect(page.locator('#side-B .joint-tree li').nth(2)).toHaveClass(/paired/);

  await page.getByRole('button', { name: 'Suggest pairs' }).click();
  await expect.poll(async () => (await state(page)).pairs.length).toBeGreaterThan(2);
  const { pairs } = await state(page);
  await expect(page.locator('#pairs-list li')).toHaveCount(pairs.length);
  expect(pairsInHash(page)).toEqual(pairs);
  await expect(page.locator('#side-A .joint-tree li.paired')).toHaveCount(pairs.length);
  await expect(page.locator('#errors .error')).toHaveCount(0);
});
