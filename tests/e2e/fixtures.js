// Shared helpers of the e2e specs: a `page` that fails the test on any console error or uncaught
// exception, waiting for the page to settle, reading rendered pixels, and a tiny glTF.
import { test as base, expect } from '@playwright/test';

export { expect };

export const test = base.extend({
  page: async ({ page }, use) => {
    const problems = [];
    page.on('console', (message) => {
      if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
    });
    page.on('pageerror', (error) => problems.push(`uncaught: ${error.message}`));
    await use(page);
    expect(problems, 'no console errors or uncaught exceptions').toEqual([]);
  },
});

/** Opens the page (optionally with a hash) and waits until both characters are loaded. */
export async function openApp(page, hash = '') {
  await page.goto(`/${hash}`, { waitUntil: 'domcontentloaded' });
  await settle(page);
}

/** Waits until the core is ready, no load is running, and both sides show a character. */
export async function settle(page) {
  await page.waitForFunction(() => {
    const s = window.__spheremorph?.state();
    return s && s.coreReady && s.idle && s.A.joints.length > 0 && s.B.joints.length > 0;
  }, null, { timeout: 30_000 });
}

export const state = (page) => page.evaluate(() => window.__spheremorph.state());

/** Waits until a side's segmentation has finished (ready or failed). */
export async function segmented(page, side) {
  await page.waitForFunction((s) => ['ready', 'failed'].includes(window.__spheremorph.state()[s].segments.state), side, {
    timeout: 30_000,
  });
  await page.waitForFunction(() => window.__spheremorph.state().idle);
  return (await state(page))[side].segments;
}

/** Puts a pairing in through the page's "Pairs as text" and waits until the page has it. */
export async function applyPairs(page, pairs) {
  const text = page.locator('#pairs-text');
  if (!(await text.isVisible())) await page.locator('.pairs-text summary').click();
  await text.fill(JSON.stringify(pairs));
  await page.getByRole('button', { name: 'Apply' }).click();
  await expect.poll(async () => (await state(page)).pairs).toEqual(pairs.pairs);
}

/** Stops the clips so that bones stay where they were measured. */
export async function pause(page) {
  const toggle = page.locator('#play-toggle');
  if ((await toggle.getAttribute('aria-pressed')) === 'true') await toggle.click();
  await expect(toggle).toHaveAttribute('aria-pressed', 'false');
}

/**
 * A bone of `side` that a click picks unambiguously, other than the root pair's (already paired):
 * {joint, name, x, y}. Prefers bones far from the other bones' click points.
 */
export async function clickableBone(page, side, avoid = []) {
  const bones = await page.evaluate((s) => window.__spheremorph.bonesScreenPositions(s), side);
  const { [side]: info } = await state(page);
  const rootName = (await state(page)).pairs[0]?.[side === 'A' ? 0 : 1];
  const candidates = bones.filter((b) => b.unambiguous && b.name !== rootName && !avoid.includes(b.name));
  expect(candidates.length, `${side} has a bone that can be clicked (of ${info.joints.length})`).toBeGreaterThan(0);
  const spread = (b) => Math.min(...bones.filter((o) => o !== b).map((o) => Math.hypot(o.x - b.x, o.y - b.y)));
  return candidates.sort((p, q) => spread(q) - spread(p))[0];
}

/** The RGBA pixels of a real screenshot of an element: {width, height, data: Buffer (4 per pixel)}. */
export async function screenshotPixels(page, selector = '#viewport canvas') {
  const png = await page.locator(selector).screenshot();
  const { width, height, rgba } = await page.evaluate(async (base64) => {
    const blob = await (await fetch(`data:image/png;base64,${base64}`)).blob();
    const bitmap = await createImageBitmap(blob);
    const c = new OffscreenCanvas(bitmap.width, bitmap.height);
    const g = c.getContext('2d');
    g.drawImage(bitmap, 0, 0);
    const { data } = g.getImageData(0, 0, bitmap.width, bitmap.height);
    let bytes = '';
    for (let i = 0; i < data.length; i += 0x8000) bytes += String.fromCharCode(...data.subarray(i, i + 0x8000));
    return { width: bitmap.width, height: bitmap.height, rgba: btoa(bytes) };
  }, png.toString('base64'));
  return { width, height, data: Buffer.from(rgba, 'base64') };
}

/** The columns [x0, x1) of a third of an image: 'left', 'right' or 'all'. */
function columnsOf(third, width) {
  if (third === 'left') return [0, Math.floor(width / 3)];
  if (third === 'right') return [Math.floor((2 * width) / 3), Math.floor((2 * width) / 3) + Math.floor(width / 3)];
  return [0, width];
}

/**
 * Counts, in a real screenshot of the 3D view, the pixels that differ from the clear colour in
 * the left and right thirds: {left, right, total}.
 */
export async function renderedPixels(page) {
  const { data, width, height } = await screenshotPixels(page);
  const clear = [0x1d, 0x24, 0x30];
  let left = 0;
  let right = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const i = 4 * (y * width + x);
      const differs = Math.abs(data[i] - clear[0]) + Math.abs(data[i + 1] - clear[1]) + Math.abs(data[i + 2] - clear[2]) > 24;
      if (!differs) continue;
      if (x < width / 3) left++;
      else if (x >= (2 * width) / 3) right++;
    }
  }
  return { left, right, total: width * height };
}

/**
 * A tiny valid skinned glTF (a tetrahedron on two joints, one clip) whose joint names are given,
 * with its buffer embedded as a data URI. Returns the JSON text.
 */
export function tinyGltf({ rootName, childName, clipName = 'Wave' }) {
  const f32 = (values) => Buffer.from(new Float32Array(values).buffer);
  const positions = f32([0, 0, 0.5, 0.5, 0, -0.3, -0.5, 0, -0.3, 0, 1.5, 0]);
  const indices = Buffer.from(new Uint16Array([0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 0]).buffer); // 2 pad
  const joints = Buffer.from(new Uint8Array([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0]));
  const weights = f32([1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0]);
  const ibm = f32([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1]);
  const times = f32([0, 1]);
  const rotations = f32([0, 0, 0, 1, 0, 0, 0.3826834, 0.9238795]);
  const parts = [positions, indices, joints, weights, ibm, times, rotations];
  const views = [];
  let offset = 0;
  for (const part of parts) {
    views.push({ buffer: 0, byteOffset: offset, byteLength: part.length });
    offset += part.length;
  }
  const data = Buffer.concat(parts);
  const gltf = {
    asset: { version: '2.0', generator: 'spheremorph e2e' },
    scene: 0,
    scenes: [{ nodes: [0, 2] }],
    nodes: [
      { name: rootName, children: [1] },
      { name: childName, translation: [0, 1, 0] },
      { name: 'body', mesh: 0, skin: 0 },
    ],
    skins: [{ joints: [0, 1], inverseBindMatrices: 4, skeleton: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, JOINTS_0: 2, WEIGHTS_0: 3 }, indices: 1 }] }],
    animations: [
      {
        name: clipName,
        samplers: [{ input: 5, output: 6, interpolation: 'LINEAR' }],
        channels: [{ sampler: 0, target: { node: 1, path: 'rotation' } }],
      },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 4, type: 'VEC3', min: [-0.5, 0, -0.3], max: [0.5, 1.5, 0.5] },
      { bufferView: 1, componentType: 5123, count: 12, type: 'SCALAR' },
      { bufferView: 2, componentType: 5121, count: 4, type: 'VEC4' },
      { bufferView: 3, componentType: 5126, count: 4, type: 'VEC4' },
      { bufferView: 4, componentType: 5126, count: 2, type: 'MAT4' },
      { bufferView: 5, componentType: 5126, count: 2, type: 'SCALAR', min: [0], max: [1] },
      { bufferView: 6, componentType: 5126, count: 2, type: 'VEC4' },
    ],
    bufferViews: views,
    buffers: [{ byteLength: data.length, uri: `data:application/octet-stream;base64,${data.toString('base64')}` }],
  };
  return JSON.stringify(gltf);
}

/**
 * Hues drawn in the right or left third of a real screenshot of the 3D view: the number of 15°
 * hue buckets that hold at least `minPixels` saturated pixels, and the raw pixels for comparing.
 */
export async function hueCount(page, third = 'right', minPixels = 150) {
  const { data, width, height } = await screenshotPixels(page);
  const [x0, x1] = columnsOf(third, width);
  const buckets = new Array(24).fill(0);
  let hash = 0;
  for (let y = 0; y < height; y++) {
    for (let x = x0; x < x1; x++) {
      const i = 4 * (y * width + x);
      const r = data[i] / 255;
      const gg = data[i + 1] / 255;
      const b = data[i + 2] / 255;
      hash = (hash * 31 + data[i] + 7 * data[i + 1] + 13 * data[i + 2]) >>> 0;
      const max = Math.max(r, gg, b);
      const min = Math.min(r, gg, b);
      if (max - min < 0.25 || max < 0.25) continue; // grey, dark or the clear colour
      const d = max - min;
      let h = max === r ? ((gg - b) / d) % 6 : max === gg ? (b - r) / d + 2 : (r - gg) / d + 4;
      h = (h * 60 + 360) % 360;
      buckets[Math.floor(h / 15) % 24]++;
    }
  }
  return { hues: buckets.filter((n) => n >= minPixels).length, hash };
}

/**
 * The pixels of a real screenshot of an element (in a third of it), by the distortion colour
 * map's sides: {blue, red, clear, total, hash}: blue and red are shrunk or enlarged colours
 * (|Eq. 7.2| above about 0.4 when unlit), clear is the views' clear colour.
 */
export async function distortionCensus(page, selector = '#viewport canvas', third = 'all') {
  const { data, width, height } = await screenshotPixels(page, selector);
  const [x0, x1] = columnsOf(third, width);
  const clear = [0x1d, 0x24, 0x30];
  const out = { blue: 0, red: 0, white: 0, clear: 0, total: 0, hash: 0 };
  for (let y = 0; y < height; y++) {
    for (let x = x0; x < x1; x++) {
      const i = 4 * (y * width + x);
      const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
      out.hash = (out.hash * 31 + r + 7 * g + 13 * b) >>> 0;
      out.total++;
      if (b - r > 30 && b > 80) out.blue++;
      else if (r - b > 30 && r > 80) out.red++;
      else if (r > 200 && g > 200 && b > 200) out.white++;
      else if (Math.abs(r - clear[0]) + Math.abs(g - clear[1]) + Math.abs(b - clear[2]) < 12) out.clear++;
    }
  }
  return out;
}

/** The directory of the shared character corpus, or null when it is absent. */
export function corpusDir(fs, path) {
  const repo = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
  const dir = process.env.SPHEREMORPH_CHARACTERS || path.resolve(repo, '../shared/characters');
  return fs.existsSync(path.join(dir, 'fox.glb')) ? dir : null;
}
