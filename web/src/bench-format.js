// The bench's rows as text, in the columns of the native `spheremorph bench` (wasm/cli/bench.cpp):
//   printf("%-24s %-9s %9d %10.4f %14.0f   area within 2: %.3f, fallbacks %d")
// and under a run, the share of each phase of stage 2 in its seconds (param JSON's phase_seconds):
//   printf("%-24s %-9s   decimate %.0f%%, project %.0f%%, …")
// Shared by the bench page (web/bench.html) and scripts/bench-web.mjs; no browser API here.
//
// A row: {input, stage: 'param'|'param-1', triangles, seconds, trianglesPerSecond, areaWithin2,
// fallbacks, roundTrip, phases} for a run (phases: the run's phase_seconds, may be absent), or {input, stage, triangles, reason} for an input that could
// not be run (reason like the native bench's: "cannot be segmented: …", "failed: …").

const left = (text, width) => String(text).padEnd(width);
const right = (text, width) => String(text).padStart(width);

/** The header line, as the native bench prints it. */
export const BENCH_HEADER = `${left('input', 24)} ${left('stage', 9)} ${right('triangles', 9)} ${right('seconds', 10)} ${right('triangles/s', 14)}`;

// The phases in the native bench's order and words.
const PHASES = [
  ['decimate', 'decimate'], ['project', 'project'], ['insert', 'insert'], ['pair_relax', 'pair relax'],
  ['amse', 'amse'], ['relax', 'relax'], ['untwist', 'untwist'], ['check', 'check'],
];

/** The line of phase shares under a run, as the native bench prints it. */
export function formatPhases(phases, seconds) {
  const shares = PHASES.map(([key, word]) => `${word} ${((100 * (phases[key] ?? 0)) / seconds).toFixed(0)}%`);
  return `${left('', 24)} ${left('', 9)}   ${shares.join(', ')}`;
}

/**
 * One row as text: a line, and for a run with phases a second line of phase shares. roundTrip
 * (seconds of the worker request, meshes included) follows the native tail.
 */
export function formatBenchRow(row) {
  const head = `${left(row.input, 24)} ${left(row.stage, 9)} ${right(row.triangles, 9)}`;
  if (row.reason) return `${head} ${right('-', 10)}   (${row.reason})`;
  const tail = `area within 2: ${row.areaWithin2.toFixed(3)}, fallbacks ${row.fallbacks}, round trip ${row.roundTrip.toFixed(4)} s`;
  const line = `${head} ${right(row.seconds.toFixed(4), 10)} ${right(row.trianglesPerSecond.toFixed(0), 14)}   ${tail}`;
  return row.phases ? `${line}\n${formatPhases(row.phases, row.seconds)}` : line;
}
