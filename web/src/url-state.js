// The page's setup in the URL, so a link reproduces it.
//
//   #a=<source>&b=<source>&pairs=<url-encoded JSON {"pairs": [["jointOfA", "jointOfB"], ...]}>
//    [&alpha=<number>&beta=<number>&piecewise=1&simplify=0]
//
// The settings of Align and Morph (Eq. 6.5's α and β, the piece-wise baseline, simplification)
// are written only where they differ from their defaults (the page's controls own those), so a
// plain link stays short.
//
// A <source> is `builtin:<id>` (biped, quadruped, hexapod: public/characters/<id>.glb), an
// http(s) URL, or a URL relative to the page. A file loaded from disk cannot be in a link; it is
// written as `local:<file name>` so that opening the link says which file to pick again.
// The query form `?a=<source>&b=<source>` is accepted too (for a link typed by hand); the hash
// wins where both name a side. The page writes only the hash, with history.replaceState.
// Example: #a=builtin:biped&b=builtin:quadruped&pairs=%7B%22pairs%22%3A%5B%5B%22hips%22%2C%22pelvis%22%5D%5D%7D

const NAME = 'url-state';

export const DEFAULT_SOURCES = Object.freeze({ A: 'builtin:biped', B: 'builtin:quadruped' });

// Reads the settings a hash gives; each missing one is left out, each unreadable one is a problem.
function readSettings(hash, problems) {
  const settings = {};
  for (const key of ['alpha', 'beta']) {
    const text = hash.get(key);
    if (text === null) continue;
    const value = Number(text);
    if (text.trim() === '' || !Number.isFinite(value) || value < 0) {
      problems.push(`${NAME}: ${key} in the link must be a number >= 0, not "${text}"; using its default`);
    } else {
      settings[key] = value;
    }
  }
  for (const key of ['piecewise', 'simplify']) {
    const text = hash.get(key);
    if (text === null) continue;
    if (text === '1' || text === '0') settings[key] = text === '1';
    else problems.push(`${NAME}: ${key} in the link must be 1 or 0, not "${text}"; using its default`);
  }
  return settings;
}

/**
 * Reads the setup from a location. Returns {sources: {A, B}, pairs: object|null, settings,
 * problems: []}. Sources missing from the URL are the defaults; `settings` holds only those the
 * hash gives ({alpha, beta, piecewise, simplify}).
 */
export function readUrlState(location = window.location) {
  const problems = [];
  const hash = new URLSearchParams(location.hash.replace(/^#/, ''));
  const query = new URLSearchParams(location.search);
  const pick = (key) => hash.get(key) || query.get(key) || null;
  const sources = { A: pick('a') || DEFAULT_SOURCES.A, B: pick('b') || DEFAULT_SOURCES.B };
  let pairs = null;
  const text = hash.get('pairs');
  if (text) {
    try {
      pairs = JSON.parse(text);
      if (!pairs || !Array.isArray(pairs.pairs)) throw new Error('no "pairs" array');
    } catch (err) {
      problems.push(`${NAME}: the pairs in the link cannot be read (${err.message}); starting from the root pair`);
      pairs = null;
    }
  }
  const settings = readSettings(hash, problems);
  return { sources, pairs, settings, problems };
}

/**
 * The hash for a setup ({sources: {A, B}, pairs, settings, defaults}); ':' and '/' of sources
 * stay readable. Settings equal to their `defaults` (or not valid numbers) are left out.
 */
export function hashFor({ sources, pairs, settings = {}, defaults = {} }) {
  const encode = (value) => encodeURIComponent(value).replace(/%3A/gi, ':').replace(/%2F/gi, '/');
  const parts = [`a=${encode(sources.A)}`, `b=${encode(sources.B)}`];
  if (pairs) parts.push(`pairs=${encodeURIComponent(JSON.stringify(pairs))}`);
  for (const key of ['alpha', 'beta']) {
    const value = settings[key];
    if (Number.isFinite(value) && value >= 0 && value !== defaults[key]) parts.push(`${key}=${value}`);
  }
  for (const key of ['piecewise', 'simplify']) {
    const value = settings[key];
    if (typeof value === 'boolean' && value !== defaults[key]) parts.push(`${key}=${value ? 1 : 0}`);
  }
  return `#${parts.join('&')}`;
}

/** Writes the setup into the hash without reloading or adding a history entry. */
export function writeUrlState(state) {
  const hash = hashFor(state);
  if (hash !== window.location.hash) {
    window.history.replaceState(null, '', `${window.location.pathname}${window.location.search}${hash}`);
  }
}
