// The SphereMorph page: two characters side by side, their skeletons, and the joint pairing
// between them. This module wires the others together and owns the page's state.
import { CharacterView, parseGltf } from './character-view.js';
import { Pairing } from './pairing.js';
import { fetchSource, isLocal, readFile } from './sources.js';
import { ErrorArea, PairsList, SidePanel, acceptDrops } from './ui.js';
import { DEFAULT_SOURCES, readUrlState, writeUrlState } from './url-state.js';
import { DISPLAY_HEIGHT, STAND_WIDTH, STAND_X, Viewer } from './viewer.js';
import { WorkerClient } from './worker-client.js';

const NAME = 'main';
const SIDES = ['A', 'B'];
const $ = (selector) => document.querySelector(selector);

const errors = new ErrorArea($('#errors'));
const report = (err) => errors.show(err instanceof Error ? err.message : String(err));
/** Shows a list of problems, collapsing long ones. */
function reportAll(problems, limit = 3) {
  problems.slice(0, limit).forEach(report);
  if (problems.length > limit) report(`… and ${problems.length - limit} more like these`);
}

// ---- state -------------------------------------------------------------------------------

/** Per side: what is shown (committed only after both the core and three.js read it). */
const sides = Object.fromEntries(
  SIDES.map((side) => [
    side,
    { source: null, name: null, summary: null, view: null, bytes: null, clip: -1, selected: -1, queue: Promise.resolve() },
  ]),
);
const pairing = new Pairing();
let pendingLoads = 0;
let restoring = true;
let coreReady = false;

const jointName = (side, j) => sides[side].summary.skeleton[j].name;
const hasJoint = (side) => (name) => Boolean(sides[side].view?.jointByName.has(name));
const bothLoaded = () => SIDES.every((side) => sides[side].summary);

// ---- parts of the page -------------------------------------------------------------------

const coreStatus = $('#core-status');
const client = new WorkerClient({
  onStatus(state, message) {
    coreReady = state === 'ready';
    coreStatus.dataset.state = state;
    coreStatus.textContent = state === 'ready' ? 'core: ready' : 'core: failed';
    if (message) report(message);
    updateButtons();
  },
});

let viewer = null;
try {
  viewer = new Viewer($('#viewport'), {
    onPick: (side, joint) => select(side, joint),
    onPickNothing: () => clearSelection(),
  });
} catch (err) {
  report(err);
}

const panels = Object.fromEntries(
  SIDES.map((side) => [
    side,
    new SidePanel($(`#side-${side}`), {
      onBuiltin: (id) => load(side, () => fetchSource(`builtin:${id}`)),
      onFile: (file) => load(side, () => readFile(file)),
      onClip: (i) => setClip(side, i),
      onSelectJoint: (joint) => select(side, joint),
    }),
  ]),
);

const pairsList = new PairsList($('#pairs-list'), (i) => {
  try {
    pairing.remove(i);
  } catch (err) {
    report(err);
  }
});

const viewport = $('#viewport');
acceptDrops(
  viewport,
  (event) => {
    const rect = viewport.getBoundingClientRect();
    return $(event.clientX < rect.left + rect.width / 2 ? '#drop-A' : '#drop-B');
  },
  (file, half) => load(half.dataset.side, () => readFile(file)),
);
// A file dropped anywhere else must not replace the page.
window.addEventListener('dragover', (event) => event.preventDefault());
window.addEventListener('drop', (event) => event.preventDefault());

const playToggle = $('#play-toggle');
function setPlaying(playing) {
  playToggle.setAttribute('aria-pressed', String(playing));
  playToggle.textContent = playing ? 'Pause' : 'Play';
  viewer?.setPlaying(playing);
}
playToggle.addEventListener('click', () => setPlaying(playToggle.getAttribute('aria-pressed') !== 'true'));
// Clips play from the start, unless the person asked their system for reduced motion.
setPlaying(!window.matchMedia('(prefers-reduced-motion: reduce)').matches);

const suggestButton = $('#suggest-pairs');
suggestButton.addEventListener('click', suggestPairs);
$('#clear-pairs').addEventListener('click', () => pairing.clear());

function updateButtons() {
  suggestButton.disabled = !(coreReady && bothLoaded() && pendingLoads === 0);
}

// ---- loading -----------------------------------------------------------------------------

/**
 * Loads a character into a side. `getData` resolves with {source, name, bytes}. The core reads
 * it first (it gives the clear message for a broken file), then three.js; only when both succeed
 * does the side change. Loads of one side run one after the other. Resolves with true on success.
 */
function load(side, getData) {
  pendingLoads++;
  updateButtons();
  const panel = panels[side];
  const run = async () => {
    panel.showProgress('reading', 0);
    let data = null;
    try {
      data = await getData();
      const summary = await client.load(side, data.name, data.bytes.slice(0), (stage, f) => panel.showProgress(stage, f));
      panel.showProgress('displaying', 1);
      let view;
      try {
        const gltf = await parseGltf(data.bytes, data.name);
        view = new CharacterView(gltf, summary, { height: DISPLAY_HEIGHT, x: STAND_X[side], footprint: STAND_WIDTH });
      } catch (err) {
        // The core now holds the new character but the page cannot show it: give it back the old.
        const old = sides[side];
        if (old.bytes) await client.load(side, old.name, old.bytes.slice(0)).catch(report);
        throw err;
      }
      commit(side, data, summary, view);
      return true;
    } catch (err) {
      const message = err instanceof Error ? err.message : String(err);
      report(data && !message.includes(data.name) ? `${message} (loading ${data.name} into ${side})` : message);
      if (sides[side].source) panel.setSource(sides[side].source); // the selector shows what is loaded
      return false;
    } finally {
      panel.hideProgress();
    }
  };
  const result = sides[side].queue.then(run);
  sides[side].queue = result;
  return result.finally(() => {
    pendingLoads--;
    updateButtons();
  });
}

function commit(side, data, summary, view) {
  const s = sides[side];
  Object.assign(s, { source: data.source, name: data.name, summary, view, bytes: data.bytes, selected: -1 });
  viewer?.setView(side, view);
  const panel = panels[side];
  panel.setSource(data.source);
  panel.setSummary(summary);
  s.clip = summary.clips.length ? 0 : -1;
  panel.setClips(summary.clips, s.clip);
  view.setClip(s.clip);
  panel.tree.setSkeleton(summary.skeleton, summary.main_root);
  if (bothLoaded()) {
    pairing.retain(hasJoint('A'), hasJoint('B'));
    pairing.setRoots(jointName('A', sides.A.summary.main_root), jointName('B', sides.B.summary.main_root));
  } else {
    refresh();
  }
}

function setClip(side, i) {
  const s = sides[side];
  if (!s.view) return;
  s.clip = i;
  s.view.setClip(i);
  viewer?.redraw();
}

// ---- selection and pairs -----------------------------------------------------------------

function select(side, joint) {
  const s = sides[side];
  if (!s.summary) return;
  s.selected = s.selected === joint ? -1 : joint;
  if (sides.A.selected >= 0 && sides.B.selected >= 0) {
    try {
      pairing.add(jointName('A', sides.A.selected), jointName('B', sides.B.selected));
    } catch (err) {
      report(err);
    }
    sides.A.selected = -1;
    sides.B.selected = -1;
  }
  refresh();
}

function clearSelection() {
  if (sides.A.selected < 0 && sides.B.selected < 0) return;
  sides.A.selected = -1;
  sides.B.selected = -1;
  refresh();
}

async function suggestPairs() {
  suggestButton.disabled = true;
  try {
    const suggestion = await client.suggestPairs();
    reportAll(pairing.replaceFrom(suggestion, hasJoint('A'), hasJoint('B')));
  } catch (err) {
    report(err);
  } finally {
    updateButtons();
  }
}

/** Redraws marks, trees and the pairs list from the state, and writes the URL. */
function refresh() {
  const colours = pairing.colours();
  for (const side of SIDES) {
    const s = sides[side];
    if (!s.summary) continue;
    const byJoint = new Map();
    s.summary.skeleton.forEach((joint, j) => {
      const colour = colours[side].get(joint.name);
      if (colour) byJoint.set(j, colour);
    });
    s.view.setMarks(byJoint, s.selected);
    panels[side].tree.setMarks(byJoint, s.selected);
  }
  pairsList.render(pairing.list());
  viewer?.redraw();
  if (!restoring && bothLoaded()) {
    writeUrlState({ sources: { A: sides.A.source, B: sides.B.source }, pairs: pairing.toJSON() });
  }
}
pairing.onChange(refresh);

// ---- the URL -----------------------------------------------------------------------------

/** Brings the page to the setup a URL describes (on start, and when the hash is edited). */
async function restore(initial) {
  restoring = true;
  const wanted = readUrlState();
  reportAll(wanted.problems);
  await Promise.all(
    SIDES.map(async (side) => {
      const source = wanted.sources[side];
      if (source === sides[side].source) return;
      if (isLocal(source) && !initial) return; // the file on screen is the one the link names
      const ok = await load(side, () => fetchSource(source));
      if (!ok && initial && source !== DEFAULT_SOURCES[side]) {
        report(`${NAME}: ${side}: showing the default character instead`);
        await load(side, () => fetchSource(DEFAULT_SOURCES[side]));
      }
    }),
  );
  if (wanted.pairs && bothLoaded()) {
    reportAll(pairing.replaceFrom(wanted.pairs, hasJoint('A'), hasJoint('B')));
    client.checkPairs(pairing.toJSON()).catch(report);
  }
  restoring = false;
  refresh();
}

window.addEventListener('hashchange', () => restore(false));
restore(true);

// ---- test hook (Playwright reads state and where bones are; it acts through real clicks) ----

window.__spheremorph = {
  state() {
    const side = (s) => ({
      source: s.source,
      name: s.name,
      joints: s.summary ? s.summary.skeleton.map((j) => j.name) : [],
      clips: s.summary ? s.summary.clips.map((c) => c.name) : [],
      clip: s.clip,
      selected: s.selected >= 0 ? s.summary.skeleton[s.selected].name : null,
    });
    return {
      coreReady,
      idle: pendingLoads === 0 && !restoring,
      A: side(sides.A),
      B: side(sides.B),
      pairs: pairing.toJSON().pairs,
      errors: [...document.querySelectorAll('#errors .error span')].map((e) => e.textContent),
    };
  },
  /** Where to click each bone of a side, in page coordinates; `unambiguous` if a click there picks it. */
  bonesScreenPositions(side) {
    if (!viewer || !sides[side].summary) return [];
    return viewer.screenJoints(side).map((s, joint) => {
      const hits = viewer.bonesAt(s.click.x, s.click.y);
      const unambiguous =
        s.visible &&
        hits.length > 0 &&
        hits[0].side === side &&
        hits[0].joint === joint &&
        (hits.length === 1 || hits[1].distance - hits[0].distance > 4);
      return { joint, name: jointName(side, joint), x: s.click.x, y: s.click.y, unambiguous };
    });
  },
};
