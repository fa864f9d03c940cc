// The page's side of the core worker: promise-based requests with progress callbacks.
// The page never blocks: every request is answered asynchronously by the worker.
import { Request } from './worker-protocol.js';

const NAME = 'worker-client';

export class WorkerClient {
  /**
   * @param {object} [options]
   * @param {(state: 'ready'|'failed', message?: string) => void} [options.onStatus]
   */
  constructor({ onStatus = () => {} } = {}) {
    this.onStatus = onStatus;
    this.nextId = 1;
    this.pending = new Map(); // id -> {resolve, reject, onProgress}
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module', name: 'spheremorph-core' });
    this.worker.onmessage = (event) => this.receive(event.data);
    this.worker.onerror = (event) => {
      event.preventDefault?.();
      this.fail(`${NAME}: the core worker failed: ${event.message || 'script error'}`);
    };
    this.worker.onmessageerror = () => this.fail(`${NAME}: a worker message could not be read`);
  }

  fail(message) {
    this.onStatus('failed', message);
    for (const { reject } of this.pending.values()) reject(new Error(message));
    this.pending.clear();
  }

  receive(msg) {
    if (msg.type === 'ready') {
      this.onStatus('ready');
      return;
    }
    if (msg.id === null && msg.type === 'error') {
      this.fail(msg.message);
      return;
    }
    const entry = this.pending.get(msg.id);
    if (!entry) return;
    switch (msg.type) {
      case 'progress':
        entry.onProgress(msg.stage, msg.fraction);
        break;
      case 'result':
        this.pending.delete(msg.id);
        entry.resolve(msg.result);
        break;
      case 'error':
        this.pending.delete(msg.id);
        entry.reject(new Error(msg.message));
        break;
      default:
        this.pending.delete(msg.id);
        entry.reject(new Error(`${NAME}: unknown reply type ${String(msg.type)}`));
    }
  }

  request(make, onProgress = () => {}, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      this.worker.postMessage(make(id), transfer);
    });
  }

  /** Loads bytes into slot 'A' or 'B'; resolves with the summary. The buffer is transferred. */
  load(slot, name, bytes, onProgress) {
    return this.request((id) => Request.load(id, slot, name, bytes), onProgress, [bytes]);
  }

  /**
   * Segments the character in slot 'A' or 'B'; resolves with {segmentation, mesh} (mesh: typed
   * arrays positions, indices, triangleSegment, skinJoints, skinWeights), rejects with the reason.
   */
  segment(slot, onProgress) {
    return this.request((id) => Request.segment(id, slot), onProgress);
  }

  /**
   * Parameterizes the last segmentation of slot 'A' or 'B' (stage 2, one sphere per segment);
   * resolves with {param, mesh, spheres} (see worker-protocol.js). Progress stages name the
   * segment's joint ("sphere <joint>").
   */
  param(slot, onProgress) {
    return this.request((id) => Request.param(id, slot), onProgress);
  }

  /**
   * Parameterizes the whole character of slot 'A' or 'B' as one sphere (the single-sphere
   * baseline; no segmentation needed); resolves like param, with param.mode "single-sphere" and
   * one sphere. It replaces the slot's last param. Progress stage: "sphere (single)".
   */
  paramSingle(slot, onProgress) {
    return this.request((id) => Request.paramSingle(id, slot), onProgress);
  }

  /**
   * Resolves with {pairs: [[a, b], ...]} proposed by the core: fitted to the segment trees (root
   * segments first) when both slots are segmented, else the skeleton suggestion (main roots first).
   */
  suggestPairs() {
    return this.request((id) => Request.suggestPairs(id));
  }

  /**
   * Resolves with the core's verdict on a pairing: {ok: true, pairs, major_tree} (major_tree only
   * when both slots are segmented: then checked for stages 3–4), or a refusal {ok: false, error:
   * the pair and the reason, pair: its index in pairing.pairs or -1}. Rejects when the core could
   * not check it (a slot empty, a broken request).
   */
  checkPairs(pairing) {
    return this.request((id) => Request.checkPairs(id, pairing));
  }

  /**
   * Merges and aligns both slots' spheres by a pairing (stages 3–4; both slots parameterized),
   * options {alpha, beta, piecewise}; resolves with {ok: true, align, spheres} (see
   * worker-protocol.js) or a refusal of the pairing {ok: false, error, pair}; rejects with the
   * core's error (a slot without spheres, bad options, a fold). Progress stages: "merge A",
   * "merge B", "align".
   */
  align(pairing, options, onProgress) {
    return this.request((id) => Request.align(id, pairing, options), onProgress);
  }

  /**
   * Aligns both slots (as align) and builds their morph (stage 5), options {alpha, beta, piecewise,
   * simplify}; resolves with {ok: true, morph, glb} (morph: the figures of `spheremorph morph
   * --json`; glb: an ArrayBuffer, the morph GLB) or a refusal of the pairing {ok: false, error,
   * pair}; rejects with the core's error. Progress stages: align's, then "relax", "remesh", "simplify",
   * "measure", "write".
   */
  morph(pairing, options, onProgress) {
    return this.request((id) => Request.morph(id, pairing, options), onProgress);
  }
}
