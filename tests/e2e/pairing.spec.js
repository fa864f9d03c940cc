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

test('a pairing stages 3–4 refuse stays as made and is shown refused, naming the pair and the reason, until fixed', async ({ page }) => {
  await openApp(page);
  const verdict = page.locator('#pair-check');
  const joint = (side, name) => page.locator(`#side-${side}`).getByRole('treeitem', { name, exact: true });
  const pair = (a, b) => page.locator(`#pairs-list li[data-a="${a}"][data-b="${b}"]`);
  const refused = page.locator('#pairs-list li.refused');
  const ancestry =
    "pair (Hand.L, Tail2): UpperArm.L is an ancestor of Hand.L in A's segment tree but FrontUpperLeg.L is not an " +
    "ancestor of Tail2 in B's";

  await test.step('segmented, the root segments are paired and accepted', async () => {
    await expect(page.locator('#pairs-list li')).toHaveCount(1);
    await expect(pair('Hips', 'Hips')).toContainText('(root segments)');
    await expect(verdict).toHaveText('Valid for merging and alignment: 1 major pair');
  });

  await test.step('pairs made by clicking joints that break ancestry: refused, the pair named and marked', async () => {
    await joint('A', 'UpperArm.L').click();
    await joint('B', 'FrontUpperLeg.L').click();
    await expect(verdict).toHaveText('Valid for merging and alignment: 2 major pairs');
    await joint('A', 'Hand.L').click();
    await joint('B', 'Tail2').click();
    await expect(verdict).toHaveText(`Refused for merging and alignment: ${ancestry}`);
    await expect(verdict).toBeVisible();
    await expect(pair('Hand.L', 'Tail2')).toHaveClass(/refused/);
    await expect(pair('Hand.L', 'Tail2')).toHaveAttribute('aria-invalid', 'true');
    await expect(refused).toHaveCount(1);
    const made = [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L'], ['Hand.L', 'Tail2']];
    expect((await state(page)).pairs, 'the pairing stays as it was made').toEqual(made);
    expect(pairsInHash(page)).toEqual(made);
    await expect(page.locator('#errors .error')).toHaveCount(0);
  });

  await test.step('the link restores the pairing, and the refusal with it', async () => {
    await page.reload({ waitUntil: 'domcontentloaded' });
    await settle(page);
    await expect(verdict).toHaveText(`Refused for merging and alignment: ${ancestry}`);
    await expect(pair('Hand.L', 'Tail2')).toHaveClass(/refused/);
  });

  await test.step('removing the pair that broke ancestry: accepted, nothing marked', async () => {
    await pair('Hand.L', 'Tail2').getByRole('button', { name: /Remove/ }).click();
    await expect(verdict).toHaveText('Valid for merging and alignment: 2 major pairs');
    await expect(refused).toHaveCount(0);
  });

  await test.step('a pairing imported as text is checked the same way', async () => {
    await page.locator('.pairs-text summary').click();
    const text = page.locator('#pairs-text');
    await expect(text).toHaveValue(JSON.stringify({ pairs: [['Hips', 'Hips'], ['UpperArm.L', 'FrontUpperLeg.L']] }));
    await text.fill(JSON.stringify({ pairs: [['Hips', 'Hips'], ['Chest', 'Head'], ['Head', 'Chest']] }));
    await page.getByRole('button', { name: 'Apply' }).click();
    await expect(verdict).toHaveText(
      "Refused for merging and alignment: pair (Chest, Head): Chest is an ancestor of Head in B's segment tree but " +
        "Head is not an ancestor of Chest in A's",
    );
    await expect(pair('Chest', 'Head')).toHaveClass(/refused/);
    await expect(refused).toHaveCount(1);
    await text.fill(JSON.stringify({ pairs: [['Hips', 'Hips'], ['Chest', 'Chest'], ['Head', 'Head']] }));
    await page.getByRole('button', { name: 'Apply' }).click();
    await expect(verdict).toHaveText('Valid for merging and alignment: 3 major pairs');
    await expect(refused).toHaveCount(0);
  });

  await test.step('Suggest pairs proposes a pairing the core accepts', async () => {
    await page.getByRole('button', { name: 'Suggest pairs' }).click();
    await expect.poll(async () => (await state(page)).pairs.length).toBeGreaterThan(3);
    const { pairs } = await state(page);
    await expect(verdict).toHaveText(`Valid for merging and alignment: ${pairs.length} major pairs`);
    await expect(page.locator('#errors .error')).toHaveCount(0);
  });
});
