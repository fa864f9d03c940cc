#!/usr/bin/env node
// The stage-2 bench in the browser's core worker: the counterpart of the native
// `build/native/spheremorph bench param [FILE...]`. Starts Vite, opens web/bench.html in the
// system Chromium (headless, Playwright), waits for it and prints its rows in the native bench's
// columns (input, stage `param` | `param-1`, triangles, seconds, triangles/s), after a line
// naming the browser. Progress goes to stderr.
//
//   node scripts/bench-web.mjs [--repeats N] [FILE...]      (npm run bench:web -- …)
//   node scripts/bench-web.mjs --morph MORPH.glb [--seconds S]
//
// With --morph, the morph player instead: the page opens MORPH.glb (`spheremorph morph -o`), plays
// it for S seconds (default 5) with the shape ratio sweeping, and prints the JavaScript time per
// frame of skinning both sides (both clips and skeletons, B's bone texture; mean of the last 120
// frames) and the frames per second, for the common mesh's triangle count.
//
// FILE: a .glb/.gltf path (served to the page by the script), builtin:<id>, or an http(s) URL.
// No FILE: the built-ins and ../shared/characters/*.glb (SPHEREMORPH_CHARACTERS overrides the
// folder). Needs the WASM module (web/generated) and public/characters: scripts/setup.sh.
// Any failure prints `error: <what>` on stderr and exits with status 2.
import { spawn } from 'node:child_process';
import { existsSync, readdirSync, statSync } from 'node:fs';
import { createServer } from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from '@playwright/test';
import { BENCH_HEADER, formatBenchRow } from '../web/src/bench-format.js';
import { BUILTINS } from '../web/src/sources.js';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const CHROMIUM = '/usr/bin/chromium';
const say = (text) => process.stderr.write(`bench-web: ${text}\n`);

class BenchError extends Error {}

function parseArgs(argv) {
  const files = [];
  let repeats = 3;
  let morph = null;
  let seconds = 5;
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === '--morph') {
      morph = argv[++i];
      if (!morph || !existsSync(morph)) throw new BenchError(`--morph takes a morph GLB that exists, not ${morph}`);
    } else if (argv[i] === '--seconds') {
      seconds = Number(argv[++i]);
      if (!(seconds >= 1 && seconds <= 600)) throw new BenchError('--seconds takes a number from 1 to 600');
    } else if (argv[i] === '--repeats') {
      repeats = Number(argv[++i]);
      if (!Number.isInteger(repeats) || repeats < 1 || repeats > 20) throw new BenchError('--repeats takes an integer from 1 to 20');
    } else if (argv[i].startsWith('--')) {
      throw new BenchError(`unknown option ${argv[i]} (usage: bench-web.mjs [--repeats N] [FILE...] | --morph MORPH.glb [--seconds S])`);
    } else {
      files.push(argv[i]);
    }
  }
  if (morph && files.length) throw new BenchError('--morph takes no other FILE');
  return { files, repeats, morph, seconds };
}

/** The morph player's frame time on `file` (see the top): prints one line. */
async function benchMorphFrame(page, url, file, seconds) {
  const state = () => page.evaluate(() => window.__spheremorph.state());
  await page.goto(url, { waitUntil: 'domcontentloaded' });
  await page.waitForFunction(() => window.__spheremorph?.state().coreReady && window.__spheremorph.state().idle, null, { timeout: 120_000 });
  await page.locator('#morph-panel .morph-file').setInputFiles(file);
  await page.waitForFunction(() => ['ready', 'failed'].includes(window.__spheremorph.state().morph.state), null, { timeout: 120_000 });
  const opened = (await state()).morph;
  if (opened.state !== 'ready' || opened.name !== path.basename(file)) throw new BenchError(`the page could not open ${file}: ${opened.reason}`);
  const triangles = await page.evaluate(() => Number(/of (\d+) common triangles/.exec(document.querySelector('#morph-panel .morph-status').textContent)?.[1]));
  await page.locator('#morph-panel .morph-auto').check();
  if ((await page.locator('#play-toggle').getAttribute('aria-pressed')) !== 'true') await page.locator('#play-toggle').click();
  const frames = await page.evaluate((ms) => new Promise((resolve) => {
    let n = 0;
    const t0 = performance.now();
    const tick = () => (performance.now() - t0 < ms ? (n++, requestAnimationFrame(tick)) : resolve(n / (ms / 1000)));
    requestAnimationFrame(tick);
  }), seconds * 1000);
  const { frameMs } = (await state()).morph;
  process.stdout.write(`morph-frame ${path.basename(file)}: ${triangles} common triangles, ${frameMs.toFixed(3)} ms of JavaScript per frame ` +
    `skinning both sides (mean of the last 120 frames), ${frames.toFixed(1)} frames/s\n`);
}

/** The native bench's default inputs: the built-ins, then the shared characters by name. */
function defaultInputs() {
  const dir = process.env.SPHEREMORPH_CHARACTERS || path.resolve(repo, '../shared/characters');
  const shared = existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.glb')).sort().map((f) => path.join(dir, f)) : [];
  if (!shared.length) say(`no characters in ${dir}: the built-ins only`);
  return [...BUILTINS.map((b) => `builtin:${b.id}`), ...shared];
}

/**
 * The page's sources for the inputs, and the local files it will fetch: a path becomes
 * bench-input/<k>/<file name>, which the script answers from disk (the page names the row by it).
 */
function sourcesOf(inputs) {
  const served = new Map();
  const sources = inputs.map((input) => {
    if (input.startsWith('builtin:') || /^https?:\/\//.test(input)) return input;
    const file = path.resolve(input);
    if (!existsSync(file) || !statSync(file).isFile()) throw new BenchError(`${input}: no such file`);
    const route = `bench-input/${served.size}/${encodeURIComponent(path.basename(file))}`;
    served.set(route, file);
    return route;
  });
  return { sources, served };
}

function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.once('error', reject);
    server.listen(0, 'localhost', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}

/** Starts Vite on the page; resolves with {process, url} once it answers. */
async function startVite(port) {
  const vite = spawn(process.execPath, [path.join(repo, 'node_modules/.bin/vite'), '--config', 'web/vite.config.js',
    '--port', String(port), '--strictPort', '--bypass-lock'], { cwd: repo, stdio: ['ignore', 'ignore', 'pipe'] });
  let stderr = '';
  vite.stderr.on('data', (chunk) => { stderr += chunk; });
  const exited = new Promise((resolve) => vite.once('exit', (code) => resolve(code)));
  const url = `http://localhost:${port}/`;
  for (const t0 = Date.now(); Date.now() - t0 < 60_000;) {
    const code = await Promise.race([exited, new Promise((resolve) => setTimeout(resolve, 250, 'running'))]);
    if (code !== 'running') throw new BenchError(`vite exited (${code}) before serving: ${stderr.trim().slice(-400)}`);
    try {
      if ((await fetch(`${url}bench.html`)).ok) return { process: vite, url };
    } catch {
      // not listening yet
    }
  }
  vite.kill();
  throw new BenchError(`vite did not answer at ${url} within 60 s`);
}

async function run({ files, repeats, morph, seconds }) {
  for (const needed of ['web/generated/spheremorph.mjs', 'public/characters/biped.glb']) {
    if (!existsSync(path.join(repo, needed))) throw new BenchError(`${needed} is missing: run scripts/setup.sh first`);
  }
  if (!existsSync(CHROMIUM)) throw new BenchError(`${CHROMIUM} is missing: run scripts/setup.sh --tests first`);
  const { sources, served } = morph ? { sources: [], served: new Map() } : sourcesOf(files.length ? files : defaultInputs());

  const vite = await startVite(await freePort());
  let browser = null;
  const stop = () => {
    browser?.close().catch(() => {});
    vite.process.kill();
  };
  process.once('SIGINT', () => {
    stop();
    process.exit(130);
  });
  try {
    browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--no-sandbox'], headless: true });
    const page = await browser.newPage();
    const problems = [];
    page.on('console', (message) => {
      const text = message.text();
      if (message.type() === 'error') problems.push(`console error: ${text}`);
      else if (text.startsWith('bench: ')) say(text.slice(7));
    });
    page.on('pageerror', (error) => problems.push(`uncaught: ${error.message}`));
    await page.route('**/bench-input/**', (route) => {
      const file = served.get(new URL(route.request().url()).pathname.replace(/^\//, ''));
      return file ? route.fulfill({ path: file, contentType: 'model/gltf-binary' }) : route.fulfill({ status: 404 });
    });
    if (morph) {
      process.stdout.write(`browser: Chromium ${browser.version()} (headless, ${CHROMIUM})\n`);
      await benchMorphFrame(page, vite.url, path.resolve(morph), seconds);
      if (problems.length) throw new BenchError(`the page reported problems:\n  ${problems.join('\n  ')}`);
      return;
    }
    await page.exposeFunction('benchRow', (row) => process.stdout.write(`${formatBenchRow(row)}\n`));

    process.stdout.write(`browser: Chromium ${browser.version()} (headless, ${CHROMIUM}), the core in a module worker, best of ${repeats}\n`);
    process.stdout.write(`${BENCH_HEADER}\n`);
    const query = new URLSearchParams([...sources.map((s) => ['input', s]), ['repeats', String(repeats)]]);
    await page.goto(`${vite.url}bench.html?${query}`, { waitUntil: 'domcontentloaded' });
    await page.waitForFunction(() => window.__bench && window.__bench.state !== 'running', null, { timeout: 0, polling: 500 });
    const { state, error, rows } = await page.evaluate(() => window.__bench);
    if (state !== 'done') throw new BenchError(`the bench page failed: ${error}`);
    if (rows.length === 0) throw new BenchError('the bench page gave no rows');
    if (problems.length) throw new BenchError(`the bench page reported problems:\n  ${problems.join('\n  ')}`);
  } finally {
    stop();
  }
}

try {
  await run(parseArgs(process.argv.slice(2)));
} catch (err) {
  process.stderr.write(`error: ${err instanceof BenchError ? err.message : err.stack || err}\n`);
  process.exitCode = 2;
}
