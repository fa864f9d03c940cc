// Where characters come from: built-ins, URLs, local files. Each becomes {source, name, bytes}.
// `source` is the link form (see url-state.js); `name` is what the core and the page show.

const NAME = 'sources';

/** The built-in characters (public/characters/<id>.glb), in page order. */
export const BUILTINS = Object.freeze([
  { id: 'biped', title: 'Biped' },
  { id: 'quadruped', title: 'Quadruped' },
  { id: 'hexapod', title: 'Hexapod' },
]);

export const isLocal = (source) => source.startsWith('local:');

/** A short text for the page: "built-in: Biped", "URL: https://…", "local file (not shareable)". */
export function describeSource(source) {
  if (source.startsWith('builtin:')) {
    const b = BUILTINS.find((x) => x.id === source.slice(8));
    return `built-in: ${b ? b.title : source.slice(8)}`;
  }
  if (isLocal(source)) return `local file ${source.slice(6)} (not shareable)`;
  return `URL: ${source}`;
}

/** The URL a link-form source is fetched from, or throws for a source that cannot be fetched. */
export function urlOf(source, base = document.baseURI) {
  if (source.startsWith('builtin:')) {
    const id = source.slice(8);
    if (!BUILTINS.some((b) => b.id === id)) {
      throw new Error(`${NAME}: there is no built-in "${id}" (there are ${BUILTINS.map((b) => b.id).join(', ')})`);
    }
    return new URL(`characters/${id}.glb`, base).href;
  }
  if (isLocal(source)) {
    throw new Error(`${NAME}: "${source.slice(6)}" was a local file, which a link cannot carry; open it again`);
  }
  let url;
  try {
    url = new URL(source, base);
  } catch {
    throw new Error(`${NAME}: "${source}" is not a URL`);
  }
  if (url.protocol !== 'http:' && url.protocol !== 'https:') {
    throw new Error(`${NAME}: only http(s) URLs, relative URLs and builtin:<id> can be loaded, not ${url.protocol}`);
  }
  return url.href;
}

function fileNameOf(url) {
  const last = new URL(url).pathname.split('/').filter(Boolean).pop() || 'character';
  try {
    return decodeURIComponent(last);
  } catch {
    return last;
  }
}

/** Fetches a link-form source. Resolves with {source, name, bytes: ArrayBuffer}. */
export async function fetchSource(source, { signal } = {}) {
  const url = urlOf(source);
  let response;
  try {
    response = await fetch(url, { signal });
  } catch (err) {
    throw new Error(`${NAME}: could not fetch ${url}: ${err.message}`);
  }
  if (!response.ok) throw new Error(`${NAME}: could not fetch ${url}: HTTP ${response.status} ${response.statusText}`);
  const bytes = await response.arrayBuffer();
  return { source, name: fileNameOf(url), bytes };
}

/** Reads a File (picker or drop). Resolves with {source: 'local:<name>', name, bytes}. */
export async function readFile(file) {
  try {
    return { source: `local:${file.name}`, name: file.name, bytes: await file.arrayBuffer() };
  } catch (err) {
    throw new Error(`${NAME}: could not read ${file.name}: ${err.message}`);
  }
}
