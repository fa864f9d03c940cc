// The core worker: runs the C++ core (WASM, Embind) off the page's thread.
// It parses characters with the same loader as the command line and answers with summaries and
// pairings, and with segmentations (JSON plus the refined mesh's typed arrays, transferred);
// see worker-protocol.js for the messages.
import createSphereMorph from '../generated/spheremorph.mjs';
import wasmUrl from '../generated/spheremorph.wasm?url';
import { Reply, requestProblem } from './worker-protocol.js';

const NAME = 'worker';
let core = null;

/** The core answers with JSON text {ok, ...}; returns the payload or throws its message. */
function unwrap(text, field) {
  let answer;
  try {
    answer = JSON.parse(text);
  } catch {
    throw new Error(`the core answered with something that is not JSON: ${String(text).slice(0, 80)}`);
  }
  if (!answer.ok) throw new Error(answer.error || 'the core failed without a message');
  return field ? answer[field] : { ok: true };
}

/** A progress callback for the core that posts throttled progress messages of request `id`. */
function progressOf(id) {
  let last = -1;
  return (stage, fraction) => {
    // Throttle: one message per 2% per stage is plenty for a progress bar.
    const f = Math.max(0, Math.min(1, Number(fraction) || 0));
    if (f === 1 || f - last >= 0.02 || f < last) {
      last = f;
      self.postMessage(Reply.progress(id, String(stage), f));
    }
  };
}

const MESH_ARRAYS = ['positions', 'indices', 'triangleSegment', 'skinJoints', 'skinWeights'];

/** Answers a request: {result, transfer} (the buffers to transfer with the result). */
function handle(msg) {
  const problem = requestProblem(msg);
  if (problem) throw new Error(problem);
  switch (msg.type) {
    case 'load':
      return { result: unwrap(core.load(msg.slot, new Uint8Array(msg.bytes), msg.name, progressOf(msg.id)), 'summary') };
    case 'segment': {
      const segmentation = unwrap(core.segment(msg.slot, progressOf(msg.id)), 'segmentation');
      const mesh = core.segmentMesh(msg.slot);
      if (!mesh) throw new Error('the core segmented the character but kept no mesh');
      const missing = MESH_ARRAYS.filter((key) => !ArrayBuffer.isView(mesh[key]));
      if (missing.length) throw new Error(`the core's segment mesh lacks ${missing.join(', ')}`);
      const out = Object.fromEntries(MESH_ARRAYS.map((key) => [key, mesh[key]]));
      return { result: { segmentation, mesh: out }, transfer: MESH_ARRAYS.map((key) => out[key].buffer) };
    }
    case 'suggest-pairs':
      return { result: unwrap(core.suggestPairs(), 'pairing') };
    case 'check-pairs':
      return { result: unwrap(core.checkPairs(JSON.stringify(msg.pairing))) };
    default:
      throw new Error(`unknown request type ${msg.type}`);
  }
}

function onMessage(event) {
  const msg = event.data;
  const id = msg && Number.isInteger(msg.id) ? msg.id : null;
  try {
    const { result, transfer = [] } = handle(msg);
    self.postMessage(Reply.result(id, result), transfer);
  } catch (err) {
    // A C++ exception that escaped the core arrives as a WebAssembly.Exception or a number.
    const text = err instanceof Error ? err.message : `the core threw ${String(err)}`;
    self.postMessage(Reply.error(id, `${NAME}: ${text}`));
  }
}

// Requests that arrive while the module instantiates wait here, in order.
const early = [];
self.onmessage = (event) => early.push(event);

createSphereMorph({ locateFile: () => wasmUrl })
  .then((Module) => {
    core = new Module.Core();
    self.onmessage = onMessage;
    self.postMessage(Reply.ready());
    for (const event of early.splice(0)) onMessage(event);
  })
  .catch((err) => {
    const message = `${NAME}: could not start the core: ${err instanceof Error ? err.message : String(err)}`;
    self.onmessage = (event) => self.postMessage(Reply.error(event.data?.id ?? null, message));
    self.postMessage(Reply.error(null, message));
    for (const event of early.splice(0)) self.onmessage(event);
  });
