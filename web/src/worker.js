// The core worker: runs the C++ core (WASM, Embind) off the page's thread.
// It parses characters with the same loader as the command line and answers with summaries and
// pairings, with segmentations, spherical parameterizations, alignments and morphs (JSON plus
// typed arrays and GLB bytes, transferred); see worker-protocol.js for the messages.
import createSphereMorph from '../generated/spheremorph.mjs';
import wasmUrl from '../generated/spheremorph.wasm?url';
import { Reply, requestProblem } from './worker-protocol.js';

const NAME = 'worker';
let core = null;

/** The core's answer, JSON text {ok, ...}, parsed; throws when it is not JSON. */
function parse(text) {
  try {
    return JSON.parse(text);
  } catch {
    throw new Error(`the core answered with something that is not JSON: ${String(text).slice(0, 80)}`);
  }
}

/** The core answers with JSON text {ok, ...}; returns the payload or throws its message. */
function unwrap(text, field) {
  const answer = parse(text);
  if (!answer.ok) throw new Error(answer.error || 'the core failed without a message');
  return field ? answer[field] : { ok: true };
}

/**
 * check-pairs and align: a refusal of the pairing (a message naming a pair, and its index) is an answer,
 * not a failure; any other {ok: false} (no characters, bad JSON) throws like unwrap.
 */
function verdict(text) {
  const answer = parse(text);
  if (!answer.ok && !Number.isInteger(answer.pair)) unwrap(text);
  return answer;
}

/**
 * A progress callback for the core that posts throttled progress messages of request `id`: every
 * new stage (stage 2 names each segment's joint), then one per 2% is plenty for a progress bar.
 */
function progressOf(id) {
  let last = -1;
  let lastStage = null;
  return (stage, fraction) => {
    const f = Math.max(0, Math.min(1, Number(fraction) || 0));
    const name = String(stage);
    if (name !== lastStage || f === 1 || f - last >= 0.02 || f < last) {
      last = f;
      lastStage = name;
      self.postMessage(Reply.progress(id, name, f));
    }
  };
}

const MESH_ARRAYS = ['positions', 'indices', 'triangleSegment', 'skinJoints', 'skinWeights'];
const PARAM_MESH_ARRAYS = [...MESH_ARRAYS, 'areaDistortion'];
const SPHERE_ARRAYS = ['sphere', 'positions', 'frame', 'ownIndices', 'areaDistortion', 'shieldIndices', 'capIndices'];

/** The typed arrays `keys` of a mesh the core handed out (null: it kept none); throws what is missing. */
function arraysOf(mesh, keys, what) {
  if (!mesh) throw new Error(`the core kept no ${what}`);
  const missing = keys.filter((key) => !ArrayBuffer.isView(mesh[key]));
  if (missing.length) throw new Error(`the core's ${what} lacks ${missing.join(', ')}`);
  return Object.fromEntries(keys.map((key) => [key, mesh[key]]));
}

const buffersOf = (arrays) => Object.values(arrays).map((a) => a.buffer);

const ALIGN_SIDE_ARRAYS = ['before', 'beforeIndices', 'beforeBoundary', 'after', 'afterIndices', 'afterBoundary'];

/** Pair i's spheres of the alignment the core kept, checked: {frame, a, b} (see Core::alignSpheres). */
function alignedPair(i) {
  const pair = core.alignSpheres(i);
  if (!pair || !ArrayBuffer.isView(pair.frame)) throw new Error(`the core kept no spheres of aligned pair ${i}`);
  return { frame: pair.frame, a: arraysOf(pair.a, ALIGN_SIDE_ARRAYS, `pair ${i}'s sphere of A`), b: arraysOf(pair.b, ALIGN_SIDE_ARRAYS, `pair ${i}'s sphere of B`) };
}

/** An align answer with every pair's spheres: {result: {ok: true, align, spheres}, transfer}. */
function withAlignedSpheres(align) {
  const spheres = align.spheres.map((_, i) => alignedPair(i));
  return { result: { ok: true, align, spheres }, transfer: spheres.flatMap((s) => [s.frame.buffer, ...buffersOf(s.a), ...buffersOf(s.b)]) };
}

/** A param answer with the meshes the core kept for it: {result: {param, mesh, spheres}, transfer}. */
function withSpheres(slot, param) {
  const mesh = arraysOf(core.paramMesh(slot), PARAM_MESH_ARRAYS, 'parameterized mesh');
  const spheres = param.spheres.map((_, i) => arraysOf(core.sphereMesh(slot, i), SPHERE_ARRAYS, `sphere ${i}`));
  return { result: { param, mesh, spheres }, transfer: [mesh, ...spheres].flatMap(buffersOf) };
}

/** Answers a request: {result, transfer} (the buffers to transfer with the result). */
function handle(msg) {
  const problem = requestProblem(msg);
  if (problem) throw new Error(problem);
  switch (msg.type) {
    case 'load':
      return { result: unwrap(core.load(msg.slot, new Uint8Array(msg.bytes), msg.name, progressOf(msg.id)), 'summary') };
    case 'segment': {
      const segmentation = unwrap(core.segment(msg.slot, progressOf(msg.id)), 'segmentation');
      const mesh = arraysOf(core.segmentMesh(msg.slot), MESH_ARRAYS, 'segment mesh');
      return { result: { segmentation, mesh }, transfer: buffersOf(mesh) };
    }
    case 'param':
      return withSpheres(msg.slot, unwrap(core.param(msg.slot, progressOf(msg.id)), 'param'));
    case 'param-single':
      return withSpheres(msg.slot, unwrap(core.paramSingle(msg.slot, progressOf(msg.id)), 'param'));
    case 'suggest-pairs':
      return { result: unwrap(core.suggestPairs(), 'pairing') };
    case 'check-pairs':
      return { result: verdict(core.checkPairs(JSON.stringify(msg.pairing))) };
    case 'align': {
      const answer = verdict(core.align(JSON.stringify(msg.pairing), JSON.stringify(msg.options), progressOf(msg.id)));
      return answer.ok ? withAlignedSpheres(answer.align) : { result: answer };
    }
    case 'morph': {
      const answer = verdict(core.morph(JSON.stringify(msg.pairing), JSON.stringify(msg.options), progressOf(msg.id)));
      if (!answer.ok) return { result: answer };
      const glb = core.takeMorphGlb();
      if (!(glb instanceof Uint8Array)) throw new Error('the core kept no morph GLB');
      return { result: { ok: true, morph: answer.morph, glb: glb.buffer }, transfer: [glb.buffer] };
    }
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
