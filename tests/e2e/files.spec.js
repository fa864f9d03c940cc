// Loading characters from files: broken files, names that look like HTML, drag and drop.
import { expect, openApp, renderedPixels, state, test, tinyGltf } from './fixtures.js';

const HOSTILE = '<img src=x onerror="window.__xss=1">';

test('a broken file shows an error and the page keeps what it had', async ({ page }) => {
  await openApp(page);
  // Make a pair first (through the joint trees) so that we can see it survive.
  await page.locator('#side-A .joint-tree li').nth(2).click();
  await page.locator('#side-B .joint-tree li').nth(2).click();
  const before = await state(page);
  expect(before.pairs.length).toBe(2);

  const bytes = Buffer.alloc(4096);
  for (let i = 0; i < bytes.length; i++) bytes[i] = (i * 2654435761) >>> 24; // deterministic noise
  await page.locator('#side-A .file-input').setInputFiles({ name: 'broken.glb', mimeType: 'model/gltf-binary', buffer: bytes });

  const error = page.locator('#errors .error');
  await expect(error).toHaveCount(1);
  await expect(error).toBeVisible();
  await expect(error).toContainText('broken.glb');
  await page.waitForFunction(() => window.__spheremorph.state().idle);

  const after = await state(page);
  expect(after.A.source).toBe('builtin:biped');
  expect(after.A.joints).toEqual(before.A.joints);
  expect(after.pairs).toEqual(before.pairs);
  await expect(page.locator('#side-A .source-label')).toHaveText('built-in: Biped');
  await expect(page.locator('#pairs-list li')).toHaveCount(2);
  const pixels = await renderedPixels(page);
  expect(pixels.left).toBeGreaterThan(pixels.total * 0.01);
  expect(pixels.right).toBeGreaterThan(pixels.total * 0.01);

  // Still working: clear and suggest pairs, and the error can be dismissed.
  await page.getByRole('button', { name: 'Clear pairs' }).click();
  await expect(page.locator('#pairs-list li')).toHaveCount(1);
  await page.getByRole('button', { name: 'Suggest pairs' }).click();
  await expect.poll(async () => (await state(page)).pairs.length).toBeGreaterThan(1);
  await error.getByRole('button').click();
  await expect(error).toHaveCount(0);
});

test('names that look like HTML render as text; local files are marked not shareable; drops load into the half they fall on', async ({ page }) => {
  await openApp(page);
  const text = tinyGltf({ rootName: HOSTILE, childName: '<b>child</b>' });
  await page.locator('#side-B .file-input').setInputFiles({
    name: `${HOSTILE}.gltf`,
    mimeType: 'model/gltf+json',
    buffer: Buffer.from(text),
  });
  await expect.poll(async () => (await state(page)).B.source).toBe(`local:${HOSTILE}.gltf`);
  await page.waitForFunction(() => window.__spheremorph.state().idle);

  const tree = page.locator('#side-B .joint-tree li');
  await expect(tree).toHaveCount(2);
  await expect(tree.nth(0)).toHaveText(HOSTILE);
  await expect(tree.nth(1)).toHaveText('<b>child</b>');
  await expect(page.locator('#side-B .source-label')).toContainText('not shareable');
  await expect(page.locator('#side-B .source-label')).toContainText(HOSTILE);
  await expect(page.locator('#side-B .summary')).toContainText(HOSTILE);
  await expect(page.locator('#pairs-list li').first()).toContainText(HOSTILE);
  expect(await page.locator('main img, footer img, main b, footer b').count()).toBe(0);
  expect(await page.evaluate(() => window.__xss)).toBeUndefined();

  // The link carries the other side and says which file it was.
  expect(new URLSearchParams(new URL(page.url()).hash.slice(1)).get('b')).toBe(`local:${HOSTILE}.gltf`);

  // Drag and drop onto the left and right halves of the view.
  const drop = async (fraction, name, root) => {
    const box = await page.locator('#viewport').boundingBox();
    const transfer = await page.evaluateHandle(
      ([fileName, content]) => {
        const dt = new DataTransfer();
        dt.items.add(new File([content], fileName, { type: 'model/gltf+json' }));
        return dt;
      },
      [name, tinyGltf({ rootName: root, childName: `${root}-tip` })],
    );
    const at = { clientX: box.x + box.width * fraction, clientY: box.y + box.height / 2 };
    await page.dispatchEvent('#viewport', 'dragover', { dataTransfer: transfer, ...at });
    await page.dispatchEvent('#viewport', 'drop', { dataTransfer: transfer, ...at });
  };
  await drop(0.2, 'left.gltf', 'leftRoot');
  await expect.poll(async () => (await state(page)).A.source).toBe('local:left.gltf');
  await drop(0.8, 'right.gltf', 'rightRoot');
  await expect.poll(async () => (await state(page)).B.source).toBe('local:right.gltf');
  await page.waitForFunction(() => window.__spheremorph.state().idle);
  expect((await state(page)).pairs).toEqual([['leftRoot', 'rightRoot']]);
  await expect(page.locator('#side-A .source-label')).toContainText('not shareable');
});
