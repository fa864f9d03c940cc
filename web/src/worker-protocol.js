// The page <-> core worker protocol: a short list of typed messages.
//
// page -> worker
//   {type: 'load', id, slot: 'A'|'B', name: string, bytes: ArrayBuffer}   (bytes are transferred)
//   {type: 'suggest-pairs', id}                                           (needs both slots loaded)
//   {type: 'check-pairs', id, pairing: {pairs: [[jointOfA, jointOfB], ...]}}
//   {type: 'segment', id, slot: 'A'|'B'}                                  (segments the loaded character)
// worker -> page
//   {type: 'ready'}                                   the core is instantiated; requests may flow
//   {type: 'progress', id, stage: string, fraction}   fraction in [0, 1]
//   {type: 'result', id, result}                      load: the summary; suggest-pairs: the
//                                                     pairing; check-pairs: {ok: true};
//                                                     segment: {segmentation, mesh} (mesh: the
//                                                     refined mesh's typed arrays, transferred)
//   {type: 'error', id, message}                      the request failed (id null: the core did
//                                                     not start); the slot keeps what it had
// Requests are answered in the order they were sent. `id` is a positive integer chosen by the page.

export const SLOTS = Object.freeze(['A', 'B']);

export const Request = Object.freeze({
  load: (id, slot, name, bytes) => ({ type: 'load', id, slot, name, bytes }),
  suggestPairs: (id) => ({ type: 'suggest-pairs', id }),
  checkPairs: (id, pairing) => ({ type: 'check-pairs', id, pairing }),
  segment: (id, slot) => ({ type: 'segment', id, slot }),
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
    case 'segment':
      if (!SLOTS.includes(msg.slot)) return `segment: slot must be 'A' or 'B', not ${String(msg.slot)}`;
      return '';
    default:
      return `unknown request type ${String(msg.type)}`;
  }
}
