// The page <-> core worker protocol: a short list of typed messages.
//
// page -> worker
//   {type: 'load', id, slot: 'A'|'B', name: string, bytes: ArrayBuffer}   (bytes are transferred)
//   {type: 'suggest-pairs', id}                                           (needs both slots loaded)
//   {type: 'check-pairs', id, pairing: {pairs: [[jointOfA, jointOfB], ...]}}
//   {type: 'segment', id, slot: 'A'|'B'}                                  (segments the loaded character)
//   {type: 'param', id, slot: 'A'|'B'}                                    (spheres of its last segmentation)
//   {type: 'param-single', id, slot: 'A'|'B'}                             (the whole character as one sphere)
//   {type: 'align', id, pairing: {pairs}, options: {alpha, beta, piecewise}} (stages 3–4 on both
//                                                     slots' spheres; needs both parameterized)
//   {type: 'morph', id, pairing: {pairs}, options: {alpha, beta, piecewise, simplify}} (stages 3–5:
//                                                     align, then the common mesh; needs both
//                                                     parameterized)
// worker -> page
//   {type: 'ready'}                                   the core is instantiated; requests may flow
//   {type: 'progress', id, stage: string, fraction}   fraction in [0, 1]; param's stages are
//                                                     "sphere <joint>", one per segment;
//                                                     align's "merge A", "merge B", "align"
//   {type: 'result', id, result}                      load: the summary; suggest-pairs: the
//                                                     pairing (fitted to the segment trees
//                                                     when both slots are segmented);
//                                                     check-pairs: the core's verdict, {ok:
//                                                     true, pairs, major_tree (both slots
//                                                     segmented)} or a refusal {ok: false,
//                                                     error, pair (index, -1: none)};
//                                                     segment: {segmentation, mesh} (mesh: the
//                                                     refined mesh's typed arrays, transferred);
//                                                     param: {param, mesh, spheres} (param: the
//                                                     CLI's `param --json`; mesh: the surface the
//                                                     spheres cover, as segment's plus
//                                                     areaDistortion per triangle; spheres[i]:
//                                                     segment i's sphere, see Core::sphereMesh);
//                                                     param-single: the same with one sphere
//                                                     (param.mode "single-sphere");
//                                                     align: {ok: true, align, spheres} (align:
//                                                     the CLI's `align --json`; spheres[i]: pair
//                                                     i's spheres before and after the exact
//                                                     alignment, see Core::alignSpheres), or a
//                                                     refusal of the pairing as check-pairs's;
//                                                     morph: {ok: true, morph, glb} (morph: the
//                                                     CLI's `morph --json`; glb: ArrayBuffer, the
//                                                     morph as `morph -o` writes it, transferred)
//                                                     or a refusal as align's. Its progress
//                                                     stages: align's, then "relax", "remesh", "simplify",
//                                                     "measure", "write"
//   {type: 'error', id, message}                      the request failed (id null: the core did
//                                                     not start); the slot keeps what it had
// Requests are answered in the order they were sent. `id` is a positive integer chosen by the page.

export const SLOTS = Object.freeze(['A', 'B']);

export const Request = Object.freeze({
  load: (id, slot, name, bytes) => ({ type: 'load', id, slot, name, bytes }),
  suggestPairs: (id) => ({ type: 'suggest-pairs', id }),
  checkPairs: (id, pairing) => ({ type: 'check-pairs', id, pairing }),
  segment: (id, slot) => ({ type: 'segment', id, slot }),
  param: (id, slot) => ({ type: 'param', id, slot }),
  paramSingle: (id, slot) => ({ type: 'param-single', id, slot }),
  align: (id, pairing, options) => ({ type: 'align', id, pairing, options }),
  morph: (id, pairing, options) => ({ type: 'morph', id, pairing, options }),
});

export const Reply = Object.freeze({
  ready: () => ({ type: 'ready' }),
  progress: (id, stage, fraction) => ({ type: 'progress', id, stage, fraction }),
  result: (id, result) => ({ type: 'result', id, result }),
  error: (id, message) => ({ type: 'error', id, message }),
});

/** Returns an error message for a malformed request, or '' when it is well formed. */
export function requestProblem(msg) {
  if (!msg || typeof msg !== 'object') return 'a request must be an object';
  if (!Number.isInteger(msg.id) || msg.id <= 0) return 'a request needs a positive integer id';
  switch (msg.type) {
    case 'load':
      if (!SLOTS.includes(msg.slot)) return `load: slot must be 'A' or 'B', not ${String(msg.slot)}`;
      if (typeof msg.name !== 'string') return 'load: name must be a string';
      if (!(msg.bytes instanceof ArrayBuffer)) return 'load: bytes must be an ArrayBuffer';
      return '';
    case 'suggest-pairs':
      return '';
    case 'check-pairs':
      if (!msg.pairing || !Array.isArray(msg.pairing.pairs)) return 'check-pairs: pairing needs a pairs array';
      return '';
    case 'align':
    case 'morph':
      if (!msg.pairing || !Array.isArray(msg.pairing.pairs)) return `${msg.type}: pairing needs a pairs array`;
      if (!msg.options || typeof msg.options !== 'object') return `${msg.type}: options must be an object`;
      return '';
    case 'segment':
    case 'param':
    case 'param-single':
      if (!SLOTS.includes(msg.slot)) return `${msg.type}: slot must be 'A' or 'B', not ${String(msg.slot)}`;
      return '';
    default:
      return `unknown request type ${String(msg.type)}`;
  }
}
