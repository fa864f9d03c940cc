// Pairing state: which joint of A goes with which joint of B, and each pair's colour.
//
// Text form, everywhere (page, URL, files, command line): {"pairs": [["jointOfA", "jointOfB"], ...]}
// with pairing names (the glTF node name, or "#<node index>" for an unnamed joint node).
// The roots are paired from the start; that pair comes first and cannot be removed. Which joints
// are the roots is the page's choice (setRoots): the main roots of the skeletons until both
// characters are segmented, then the joints of the two root segments, which stages 3–4 need.
// Each joint is in at most one pair: adding a pair replaces the pairs that used its joints.

const NAME = 'pairing';

/** A distinct, stable colour for pair i (golden-angle hues), as a CSS hex string. */
export function pairColour(i) {
  const h = ((i * 137.508 + 30) % 360) / 360;
  const s = 0.75;
  const l = 0.58;
  const f = (n) => {
    const k = (n + h * 12) % 12;
    const a = s * Math.min(l, 1 - l);
    const c = l - a * Math.max(-1, Math.min(k - 3, 9 - k, 1));
    return Math.round(c * 255).toString(16).padStart(2, '0');
  };
  return `#${f(0)}${f(8)}${f(4)}`;
}

export class Pairing {
  constructor() {
    this.root = null; // [nameA, nameB] or null while a side is missing
    this.rootKind = 'main roots'; // what the root pair is, as the pair list says it
    this.rest = []; // further pairs, in the order they were made
    this.listeners = new Set();
  }

  onChange(listener) {
    this.listeners.add(listener);
  }

  changed() {
    for (const listener of this.listeners) listener(this);
  }

  /** All pairs, root pair first: [{a, b, colour, root}] (the root pair also has its `kind`). */
  list() {
    const all = this.root ? [{ a: this.root[0], b: this.root[1], root: true, kind: this.rootKind }] : [];
    for (const [a, b] of this.rest) all.push({ a, b, root: false });
    return all.map((p, i) => ({ ...p, colour: pairColour(i) }));
  }

  /** The pairs as the text-form object. */
  toJSON() {
    return { pairs: this.list().map((p) => [p.a, p.b]) };
  }

  /**
   * Sets the root pair (kind: what the two joints are, e.g. 'main roots' or 'root segments');
   * drops other pairs that used either root. Notifies only when something changed.
   */
  setRoots(a, b, kind = 'main roots') {
    const root = a !== null && b !== null ? [a, b] : null;
    const rest = root ? this.rest.filter(([x, y]) => x !== a && y !== b) : this.rest;
    const same = root?.[0] === this.root?.[0] && root?.[1] === this.root?.[1] && kind === this.rootKind;
    if (same && rest.length === this.rest.length) return;
    Object.assign(this, { root, rest, rootKind: kind });
    this.changed();
  }

  /**
   * Pairs joint a of A with joint b of B. Throws when a or b is one of the paired roots (unless
   * it is exactly the root pair, which is then a no-op).
   */
  add(a, b, { notify = true } = {}) {
    if (typeof a !== 'string' || typeof b !== 'string') throw new Error(`${NAME}: joint names must be strings`);
    if (this.root && a === this.root[0] && b === this.root[1]) return;
    if (this.root && (a === this.root[0] || b === this.root[1])) {
      throw new Error(`${NAME}: the ${this.rootKind} are already paired with each other; pick other joints`);
    }
    this.rest = this.rest.filter(([x, y]) => x !== a && y !== b);
    this.rest.push([a, b]);
    if (notify) this.changed();
  }

  /** Removes pair i of list() (the root pair, i = 0, stays). */
  remove(i) {
    const offset = this.root ? 1 : 0;
    if (i < offset || i - offset >= this.rest.length) throw new Error(`${NAME}: no removable pair ${i}`);
    this.rest.splice(i - offset, 1);
    this.changed();
  }

  clear() {
    this.rest = [];
    this.changed();
  }

  /**
   * Replaces the non-root pairs with those of a text-form object, keeping only pairs whose names
   * exist (hasA(name), hasB(name)). Returns a list of problems (strings) for what was dropped.
   */
  replaceFrom(json, hasA, hasB) {
    const problems = [];
    if (!json || !Array.isArray(json.pairs)) {
      return [`${NAME}: a pairing must look like {"pairs": [["jointOfA", "jointOfB"], ...]}`];
    }
    this.rest = [];
    json.pairs.forEach((pair, i) => {
      if (!Array.isArray(pair) || pair.length !== 2 || typeof pair[0] !== 'string' || typeof pair[1] !== 'string') {
        problems.push(`${NAME}: pair ${i} is not ["jointOfA", "jointOfB"]`);
        return;
      }
      const [a, b] = pair;
      if (!hasA(a)) return problems.push(`${NAME}: pair ${i}: A has no joint "${a}"`);
      if (!hasB(b)) return problems.push(`${NAME}: pair ${i}: B has no joint "${b}"`);
      try {
        this.add(a, b, { notify: false });
      } catch (err) {
        problems.push(`${NAME}: pair ${i} ("${a}", "${b}") was dropped: ${err.message.replace(`${NAME}: `, '')}`);
      }
    });
    this.changed();
    return problems;
  }

  /** Drops pairs whose joints no longer exist (after a side changed character). */
  retain(hasA, hasB) {
    const before = this.rest.length;
    this.rest = this.rest.filter(([a, b]) => hasA(a) && hasB(b));
    if (this.rest.length !== before) this.changed();
  }

  /** Colour by joint name on each side: {A: Map(name -> colour), B: Map(name -> colour)}. */
  colours() {
    const A = new Map();
    const B = new Map();
    for (const p of this.list()) {
      A.set(p.a, p.colour);
      B.set(p.b, p.colour);
    }
    return { A, B };
  }
}
