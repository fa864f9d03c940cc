// The bench page (web/bench.html): stage 2 in the real core worker, per input, in both modes:
// `param` (hierarchical, one sphere per segment) and `param-1` (the single-sphere baseline), the
// best of `repeats` runs each, after one load and one segmentation. The seconds are the core's
// own (SphereParameterization::seconds, the stage alone, as the native `spheremorph bench param`
// prints them), measured inside the worker; the round trip of the request is kept beside them.
//
// Query: ?input=<source>&input=…&repeats=N, sources in the page's link form (builtin:<id>, or an
// http(s) or relative URL; see sources.js); no input: the built-ins. Results: window.__bench
// ({state: 'running'|'done'|'failed', rows, error}), the <pre> on the page, and, when the page
// is driven by scripts/bench-web.mjs, window.benchRow(row) per row as it comes.
import { BENCH_HEADER, formatBenchRow } from './bench-format.js';
import { BUILTINS, fetchSource } from './sources.js';
import { WorkerClient } from './worker-client.js';

const query = new URLSearchParams(location.search);
const inputs = query.getAll('input').filter(Boolean);
if (!inputs.length) inputs.push(...BUILTINS.map((b) => `builtin:${b.id}`));
const repeats = Math.min(20, Math.max(1, Number.parseInt(query.get('repeats') ?? '3', 10) || 3));

const bench = { state: 'running', rows: [], error: '', inputs, repeats };
window.__bench = bench;

const statusLine = document.querySelector('#bench-status');
const rowsText = document.querySelector('#bench-rows');
rowsText.textContent = `${BENCH_HEADER}\n`;

function status(state, text) {
  statusLine.dataset.state = state;
  statusLine.textContent = text;
}

/** Progress for people (the status line) and for scripts/bench-web.mjs (console.info, "bench: …"). */
function progress(text) {
  status('running', text);
  console.info(`bench: ${text}`);
}

function addRow(row) {
  bench.rows.push(row);
  rowsText.textContent += `${formatBenchRow(row)}\n`;
  window.benchRow?.(row);
}

/** A failure's message without the worker's "worker: " prefix, as the native bench words it. */
const reasonOf = (err) => (err instanceof Error ? err.message : String(err)).replace(/^worker: /, '');

const MODES = [
  { stage: 'param', run: (client) => client.param('A') },
  { stage: 'param-1', run: (client) => client.paramSingle('A') },
];

/** Best of `repeats` runs of one mode on the character in slot A: a row. */
async function benchMode(client, input, triangles, { stage, run }) {
  let best = null;
  let roundTrip = Infinity;
  try {
    for (let r = 1; r <= repeats; r++) {
      progress(`${input} ${stage} run ${r}/${repeats}`);
      const t0 = performance.now();
      const { param } = await run(client);
      roundTrip = Math.min(roundTrip, (performance.now() - t0) / 1000);
      if (!best || param.seconds < best.seconds) best = param;
    }
  } catch (err) {
    return { input, stage, triangles, reason: `failed: ${reasonOf(err)}` };
  }
  return {
    input,
    stage,
    triangles: best.triangles,
    seconds: best.seconds,
    trianglesPerSecond: best.triangles_per_second,
    areaWithin2: best.area_within_2,
    fallbacks: best.fallback_insertions,
    roundTrip,
    phases: best.phase_seconds,
  };
}

/** Loads, segments and parameterizes one input in both modes; adds its rows. */
async function benchInput(client, source) {
  let input = source;
  let triangles = 0;
  try {
    progress(`${source} load`);
    const { name, bytes } = await fetchSource(source);
    if (!source.startsWith('builtin:')) input = name; // the native bench names files by file name
    triangles = (await client.load('A', name, bytes)).triangles;
  } catch (err) {
    addRow({ input, stage: 'param', triangles, reason: `cannot be loaded: ${reasonOf(err)}` });
    return;
  }
  try {
    progress(`${input} segment`);
    await client.segment('A');
  } catch (err) {
    // Like the native bench: one row, and neither mode runs.
    addRow({ input, stage: 'param', triangles, reason: `cannot be segmented: ${reasonOf(err)}` });
    return;
  }
  for (const mode of MODES) addRow(await benchMode(client, input, triangles, mode));
}

async function main() {
  const client = await new Promise((resolve, reject) => {
    const c = new WorkerClient({ onStatus: (state, message) => (state === 'ready' ? resolve(c) : reject(new Error(message))) });
  });
  const t0 = performance.now();
  for (const source of inputs) await benchInput(client, source);
  bench.state = 'done';
  status('done', `done: ${bench.rows.length} rows in ${((performance.now() - t0) / 1000).toFixed(1)} s (best of ${repeats})`);
}

main().catch((err) => {
  bench.state = 'failed';
  bench.error = reasonOf(err);
  status('failed', `bench failed: ${bench.error}`);
  console.error(`bench: ${bench.error}`);
});
