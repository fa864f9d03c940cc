// The SphereMorph page: two characters side by side, their skeletons, the joint pairing between
// them, their segments, the segments' spheres, the alignment of the spheres by the pairs, and the
// morph of one character into the other. This module wires the others together and owns the
// page's state.
import { AlignPanel } from './align-panel.js';
import { AlignView } from './align-view.js';
import { CharacterView, parseGltf } from './character-view.js';
import { distortionClasses, distortionColours, distortionGradientCss } from './distortion-colours.js';
import { readMorph } from './morph-file.js';
import { MorphPanel, describeMorph, morphStages } from './morph-panel.js';
import { MorphView } from './morph-view.js';
import { Pairing } from './pairing.js';
import { SegmentOverlay } from './segment-overlay.js';
import { readSegmentation } from './segmentation.js';
import { SpherePanel, describeSphere } from './sphere-panel.js';
import { SphereView } from './sphere-view.js';
import { fetchSource, isLocal, readFile } from './sources.js';
import { ErrorArea, PairsList, SidePanel, acceptDrops } from './ui.js';
import { DEFAULT_SOURCES, readUrlState, writeUrlState } from './url-state.js';
import { DISPLAY_HEIGHT, STAND_WIDTH, STAND_X, Viewer } from './viewer.js';
import { WorkerClient } from './worker-client.js';

const NAME = 'main';
const SIDES = ['A', 'B'];
const $ = (selector) => document.querySelector(selector);

// Each side's panel, from the one template of index.html.
for (const side of SIDES) $(`#side-${side}`).append($('#side-panel').content.cloneNode(true));

const errors = new ErrorArea($('#errors'));
const report = (err) => errors.show(err instanceof Error ? err.message : String(err));
/** Shows a list of problems, collapsing long ones. */
function reportAll(problems, limit = 3) {
  problems.slice(0, limit).forEach(report);
  if (problems.length > limit) report(`… and ${problems.length - limit} more like these`);
}

// ---- state -------------------------------------------------------------------------------

/** A side's segmentation before it has one (see `sides`). */
const noSegmentation = () => ({ state: 'none', info: null, reason: '', pinned: -1, previewed: -1, hovered: -1 });

/** Per side: what is shown (committed only after both the core and three.js read it). */
const sides = Object.fromEntries(
  SIDES.map((side) => [
    side,
    {
      source: null, name: null, summary: null, view: null, bytes: null, clip: -1, selected: -1, queue: Promise.resolve(),
      // The segmentation: state 'none'|'pending'|'ready'|'failed'; info from readSegmentation;
      // pinned: the segment clicked in the segment tree; previewed: the one hovered there.
      seg: noSegmentation(),
      // The spheres of that segmentation: state 'none'|'running'|'ready'|'failed'; param: the
      // core's answer (figures per sphere and in total).
      sphere: { state: 'none', param: null, reason: '' },
    },
  ]),
);
const pairing = new Pairing();
let pendingLoads = 0;
let restoring = true;
let coreReady = false;
let segmentsShown = false;
let distortionShown = false;
/**
 * The alignment of both sides' spheres (stages 3–4): state 'none'|'running'|'ready'|'failed';
 * result: the worker's {align, spheres}; params: the sides' sphere answers it aligned (a result
 * for spheres replaced meanwhile is dropped); shown: the pair in the view (-1: none).
 */
const noAlignment = () => ({ state: 'none', result: null, params: null, reason: '', shown: -1 });
let alignment = noAlignment();
/**
 * The morph (stages 3–5, or a morph GLB opened): state 'none'|'running'|'ready'|'failed'; figures:
 * the core's answer (null for an opened file); bytes: the morph GLB (for Save); name: what it is.
 */
const noMorph = () => ({ state: 'none', figures: null, bytes: null, name: '', reason: '' });
let morph = noMorph();
/** The sweep of the shape ratio while they walk: on, and its clock (s). */
const sweep = { on: false, time: 0, shownAt: 0 };
const SWEEP_PERIOD = 8;

const jointName = (side, j) => sides[side].summary.skeleton[j].name;
const hasJoint = (side) => (name) => Boolean(sides[side].view?.jointByName.has(name));
/** Why joint `name` of a side cannot be paired ('' when it can): it owns no segment. */
function unpairable(side, name) {
  const { seg } = sides[side];
  return seg.state === 'ready' && !seg.info.owner.has(name) ? seg.info.reasonFor(name) : '';
}
/** Joints that exist and may be paired. */
const pairable = (side) => (name) => hasJoint(side)(name) && !unpairable(side, name);
const bothLoaded = () => SIDES.every((side) => sides[side].summary);
const bothSegmented = () => SIDES.every((side) => sides[side].seg.state === 'ready');
const mainRoot = (side) => jointName(side, sides[side].summary.main_root);
/**
 * A side's joint in the root pair: the joint of its root segment once it is segmented (stages 3–4
 * pair the root segments; a main root often owns no segment), its main root before or without.
 */
function rootJoint(side) {
  const { seg } = sides[side];
  return seg.state === 'ready' ? seg.info.segments[rootSegment(seg.info)].joint : mainRoot(side);
}
/** Puts the root pair on the sides' current root joints (see rootJoint). */
function updateRoots() {
  if (!bothLoaded()) return;
  const segmented = SIDES.filter((side) => sides[side].seg.state === 'ready').length;
  pairing.setRoots(rootJoint('A'), rootJoint('B'), ['main roots', 'roots', 'root segments'][segmented]);
}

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
    onPickSegment: (hit) => pinSegment(hit.side, hit.segment),
    onHoverSegment: (hit) => hoverSegment(hit),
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
      onHoverSegment: (i) => {
        sides[side].seg.previewed = i;
        showHighlight(side);
      },
      onClickSegment: (i) => pinSegment(side, i),
    }),
  ]),
);
const spherePanels = Object.fromEntries(
  SIDES.map((side) => [side, new SpherePanel($(`#side-${side} .sphere-stage`), () => parameterize(side))]),
);

const alignPanel = new AlignPanel($('#align-panel'), $('#align-figure'), {
  onRun: (options) => align(options),
  onPick: (i) => showAlignedPair(i),
  onPhase: () => showAlignedPair(alignment.shown),
});

const morphPanel = new MorphPanel($('#morph-panel'), {
  onRun: (options) => runMorph(options),
  onOpen: (file) => openMorph(file),
  onSave: () => saveMorph(),
  onView: (shown) => viewer?.showMorph(shown),
  onShown: (what) => withMorphView((view) => view.setShown(what)),
  onShape: (u) => withMorphView((view) => view.setShape(u)),
  onTexture: (u) => withMorphView((view) => view.setTexture(u)),
  onSweep: (on) => (sweep.on = on),
  onChecker: (on) => withMorphView((view) => view.setChecker(on)),
  onScale: (s) => withMorphView((view) => view.setUserScale(s)),
  onClips: (iA, iB) => withMorphView((view) => view.setClips(iA, iB)),
});

// The Align and Morph settings a link leaves out: as the page's controls start.
const DEFAULT_SETTINGS = Object.freeze({ ...alignPanel.defaultSettings(), simplify: morphPanel.simplify.defaultChecked });
alignPanel.onSettingsChange(() => writeUrl());
morphPanel.simplify.addEventListener('change', () => writeUrl());

const pairsList = new PairsList($('#pairs-list'), $('#pair-check'), (i) => {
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

// The character is shown textured, by segments or by area distortion: the two toggles exclude
// each other.
const segmentsToggle = $('#segments-toggle');
const distortionToggle = $('#distortion-toggle');
function showOverlays(segments, distortion) {
  segmentsShown = segments;
  distortionShown = distortion;
  segmentsToggle.setAttribute('aria-pressed', String(segmentsShown));
  distortionToggle.setAttribute('aria-pressed', String(distortionShown));
  for (const side of SIDES) showHighlight(side);
  if (!segmentsShown && !distortionShown) hoverSegment(null);
}
segmentsToggle.addEventListener('click', () => showOverlays(!segmentsShown, false));
distortionToggle.addEventListener('click', () => showOverlays(false, !distortionShown));

const notice = $('#pair-notice');
const segmentLabel = $('#segment-label');

const suggestButton = $('#suggest-pairs');
suggestButton.addEventListener('click', suggestPairs);
$('#clear-pairs').addEventListener('click', () => pairing.clear());

// The pairing's text form, to copy or to edit and apply.
const pairsText = $('#pairs-text');
$('#apply-pairs').addEventListener('click', () => {
  let json;
  try {
    json = JSON.parse(pairsText.value);
  } catch (err) {
    report(`${NAME}: the pairs text is not JSON (${err.message})`);
    return;
  }
  replacePairs(json);
});

function updateButtons() {
  suggestButton.disabled = !(coreReady && bothLoaded() && pendingLoads === 0);
  for (const side of SIDES) {
    const s = sides[side];
    spherePanels[side].setEnabled(coreReady && s.seg.state === 'ready' && s.sphere.state !== 'running');
  }
  distortionToggle.disabled = !SIDES.some((side) => sides[side].sphere.state === 'ready');
  // Align and Morph both keep the core busy for a while: one at a time.
  const coreFree = coreReady && bothSegmented() && pendingLoads === 0 && alignment.state !== 'running' && morph.state !== 'running';
  alignPanel.setEnabled(coreFree);
  morphPanel.setEnabled(coreFree);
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
      await segment(side); // never fails: a character without segments is still loaded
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
  // The segmentation belonged to the previous character; segment() makes this one's.
  Object.assign(s, { source: data.source, name: data.name, summary, view, bytes: data.bytes, selected: -1, seg: noSegmentation() });
  viewer?.setView(side, view);
  // A new character is what the person wants to see; the morph stays, a click away.
  viewer?.showMorph(false);
  morphPanel.setViewShown(false);
  const panel = panels[side];
  panel.setSource(data.source);
  panel.setSummary(summary);
  s.clip = summary.clips.length ? 0 : -1;
  panel.setClips(summary.clips, s.clip);
  view.setClip(s.clip);
  panel.tree.setSkeleton(summary.skeleton, summary.main_root);
  if (bothLoaded()) pairing.retain(hasJoint('A'), hasJoint('B'));
  updateRoots();
  refresh();
}

// ---- segments ----------------------------------------------------------------------------

/**
 * Asks the core to segment a side's (just committed) character and puts the overlay on it. A
 * segmentation that fails leaves the character as it is and says why on the side.
 */
async function segment(side) {
  const s = sides[side];
  const { view } = s;
  const panel = panels[side];
  s.seg = { ...noSegmentation(), state: 'pending' };
  panel.setSegments('pending');
  checkPairs(); // not until both sides are segmented again
  clearSpheres(side); // the core dropped them with the segmentation they covered
  applySegmentRule(side);
  let next;
  try {
    const { segmentation, mesh } = await client.segment(side, (stage, f) => panel.showProgress(`segmenting: ${stage}`, f));
    const info = readSegmentation(segmentation);
    if (s.view !== view) return; // replaced meanwhile: that load segments its own character
    view.setSegments(new SegmentOverlay(mesh, info.segments.length, view.skinBinding()));
    next = { ...s.seg, state: 'ready', info };
    panel.setSegments('ready', { segments: info.segments });
  } catch (err) {
    if (s.view !== view) return;
    const reason = (err instanceof Error ? err.message : String(err)).replace(/^worker: /, '');
    next = { ...s.seg, state: 'failed', reason };
    panel.setSegments('failed', { reason });
  }
  s.seg = next;
  updateRoots();
  applySegmentRule(side);
  showHighlight(side);
  updateButtons();
  refresh();
  checkPairs();
}

/** Pins segment i of a side (clicked in the tree or on the character); clicking it again unpins it. */
function pinSegment(side, i) {
  const { seg } = sides[side];
  if (seg.state !== 'ready') return;
  seg.pinned = seg.pinned === i ? -1 : i;
  showHighlight(side);
}

/**
 * Only joints that own a segment can be paired: marks the others in the joint tree and drops the
 * pairs that use them (with a message). The root pair is on joints that own one (updateRoots).
 */
function applySegmentRule(side) {
  const s = sides[side];
  if (!s.summary) return;
  const reasons = new Map();
  s.summary.skeleton.forEach((joint, j) => {
    const reason = unpairable(side, joint.name);
    if (reason) reasons.set(j, reason);
  });
  panels[side].tree.setUnpairable(reasons);
  if (s.selected >= 0 && reasons.has(s.selected)) s.selected = -1;
  if (!bothLoaded()) return;
  const dropped = pairing.list().filter((p) => unpairable('A', p.a) || unpairable('B', p.b));
  if (!dropped.length) return;
  reportAll(dropped.map((p) => `${NAME}: pair ("${p.a}", "${p.b}") was dropped: ${unpairable('A', p.a) || unpairable('B', p.b)}`));
  pairing.retain(pairable('A'), pairable('B'));
}

/**
 * Drops the pairs of a text-form pairing that name joints owning no segment, with the reason, and
 * the root pair, silently: the page always has it. The root pair of the text may be the current
 * one or the main roots (a link made before both sides were segmented, or by an older page): both
 * mean the page's root pair. Returns {json, problems}; malformed pairs are left for
 * Pairing.replaceFrom to report.
 */
function filterPairs(json) {
  if (!json || !Array.isArray(json.pairs)) return { json, problems: [] };
  const problems = [];
  const { root } = pairing;
  const isRoot = ([a, b]) => root && ((a === root[0] && b === root[1]) || (a === mainRoot('A') && b === mainRoot('B')));
  const pairs = json.pairs.filter((pair, i) => {
    if (!Array.isArray(pair) || typeof pair[0] !== 'string' || typeof pair[1] !== 'string') return true;
    if (isRoot(pair)) return false;
    const reason = unpairable('A', pair[0]) || unpairable('B', pair[1]);
    if (reason) problems.push(`${NAME}: pair ${i} ("${pair[0]}", "${pair[1]}") was dropped: ${reason}`);
    return !reason;
  });
  return { json: { ...json, pairs }, problems };
}

/** Replaces the pairs with a text-form pairing, reporting what was dropped and why. */
function replacePairs(json) {
  const filtered = filterPairs(json);
  reportAll([...filtered.problems, ...pairing.replaceFrom(filtered.json, hasJoint('A'), hasJoint('B'))]);
}

let lastCheck = 0; // the id of the newest check: the answers of older ones are dropped

/**
 * Asks the core whether stages 3–4 accept the pairing (once both sides are segmented) and shows
 * its verdict next to the pairs list: accepted, or refused naming the pair and the reason, that
 * pair marked. Called after every change of the pairs or of a segmentation. The pairing stays as
 * it is either way; a failed request is shown there too.
 */
async function checkPairs() {
  const id = ++lastCheck;
  if (!bothLoaded() || !bothSegmented()) {
    pairsList.showCheck({ state: 'none' });
    return;
  }
  pairsList.showCheck({ state: 'pending' });
  let check;
  try {
    const answer = await client.checkPairs(pairing.toJSON());
    if (!answer.ok) check = { state: 'refused', message: answer.error, pair: answer.pair ?? -1 };
    else if (!answer.major_tree) check = { state: 'failed', message: 'the core holds no segmentation of one side' };
    else check = { state: 'ok', pairs: answer.pairs };
  } catch (err) {
    check = { state: 'failed', message: (err instanceof Error ? err.message : String(err)).replace(/^worker: /, '') };
  }
  if (id === lastCheck) pairsList.showCheck(check);
}

/**
 * Shows a side's overlay when segments are on or a segment is highlighted from the tree, with the
 * highlighted segment (previewed, else pinned) bright and the others dimmed.
 */
function showHighlight(side) {
  const { view, seg } = sides[side];
  if (!view) return;
  const highlighted = seg.state === 'ready' ? (seg.previewed >= 0 ? seg.previewed : seg.pinned) : -1;
  view.segments?.highlight(highlighted);
  view.distortion?.highlight(highlighted);
  view.showOverlay(distortionShown && view.distortion ? 'distortion' : segmentsShown || highlighted >= 0 ? 'segments' : null);
  panels[side].segmentTree.setHighlighted(highlighted, seg.hovered);
  showSphere(side, highlighted);
  viewer?.redraw();
}

// ---- spheres -----------------------------------------------------------------------------

const sphereStrip = $('#spheres');
$('#spheres .legend-bar').style.background = distortionGradientCss();
const sphereFigures = Object.fromEntries(SIDES.map((side) => [side, $(`#sphere-${side}`)]));
const sphereViews = { A: undefined, B: undefined }; // made when a side first has spheres

/** A side's sphere view (null when WebGL would not give it a canvas: reported once). */
function sphereViewOf(side) {
  if (sphereViews[side] === undefined) {
    try {
      sphereViews[side] = new SphereView(sphereFigures[side].querySelector('canvas'));
    } catch (err) {
      report(err);
      sphereViews[side] = null;
    }
  }
  return sphereViews[side];
}

/** Shows or hides the spheres' strip and each side's figure by whether the side has spheres. */
function showSphereStrip() {
  for (const side of SIDES) sphereFigures[side].hidden = sides[side].sphere.state !== 'ready';
  sphereStrip.hidden = SIDES.every((side) => sphereFigures[side].hidden);
}

/** Shows segment i's sphere (-1: none) in the side's sphere view, with its figures. */
function showSphere(side, i) {
  const { sphere } = sides[side];
  if (sphere.state !== 'ready') return;
  const caption = sphereFigures[side].querySelector('figcaption');
  try {
    sphereViewOf(side)?.show(i);
    caption.textContent = i >= 0 ? describeSphere(sphere.param.spheres[i]) : 'Pick a segment (in the tree or on the character) to see its sphere';
  } catch (err) {
    report(err);
  }
}

/** Forgets a side's spheres (a new character or segmentation). */
function clearSpheres(side) {
  const s = sides[side];
  s.sphere = { state: 'none', param: null, reason: '' };
  s.view?.setDistortion(null);
  sphereViews[side]?.setSpheres([]);
  spherePanels[side].clear();
  clearAlignment();
  showSphereStrip();
  updateButtons();
}

/** The root of a segmentation's tree (the segment with no parent joint). */
const rootSegment = (info) => Math.max(0, info.segments.findIndex((x) => x.parent_joint === null || x.parent_joint === undefined));

/**
 * Asks the core for a side's spheres (stage 2, on its current segmentation), showing which
 * segment it is on; then the sphere view, the heat map and the totals. Runs after the side's
 * pending loads; a result for a character or segmentation replaced meanwhile is dropped. A
 * failure says why on the side and leaves the rest of the page as it was. `onProgress` also
 * hears the progress (Align shows it while it makes the spheres it needs).
 */
function parameterize(side, onProgress = () => {}) {
  const s = sides[side];
  if (s.seg.state !== 'ready' || s.sphere.state === 'running') return Promise.resolve();
  const { view } = s;
  const { info } = s.seg;
  const panel = spherePanels[side];
  const stale = () => s.view !== view || s.seg.info !== info;
  s.sphere = { state: 'running', param: null, reason: '' };
  panel.running();
  updateButtons();
  const run = async () => {
    if (stale()) return; // a new segmentation has no spheres yet (segment() cleared them)
    try {
      const progress = (stage, f) => stale() || (panel.showProgress(stage, f), onProgress(stage, f));
      const { param, mesh, spheres } = await client.param(side, progress);
      if (stale()) return;
      if (param.spheres.length !== info.segments.length || spheres.length !== info.segments.length) {
        throw new Error(`${NAME}: ${param.spheres.length} spheres for ${info.segments.length} segments`);
      }
      const triangleRgb = distortionColours(mesh.areaDistortion);
      view.setDistortion(new SegmentOverlay(mesh, info.segments.length, view.skinBinding(), { name: 'distortion', triangleRgb }));
      s.sphere = { state: 'ready', param, reason: '' };
      clearAlignment(); // the core dropped it with the spheres it aligned
      showSphereStrip(); // the view's canvas gets its size before its first frame
      sphereViewOf(side)?.setSpheres(spheres);
      panel.done(param);
      if (s.seg.pinned < 0 && s.seg.previewed < 0) s.seg.pinned = rootSegment(info); // a sphere to see at once
    } catch (err) {
      if (stale()) return;
      const reason = (err instanceof Error ? err.message : String(err)).replace(/^worker: /, '');
      s.sphere = { state: 'failed', param: null, reason };
      view.setDistortion(null);
      panel.failed(reason);
      report(`${NAME}: the spheres of ${side} failed: ${reason}`);
    }
    showSphereStrip();
    showHighlight(side);
    updateButtons();
  };
  const result = s.queue.then(run);
  s.queue = result;
  return result;
}

// ---- alignment ---------------------------------------------------------------------------

const alignFigure = $('#align-figure');
let alignView; // made when a result is first shown (null: WebGL would not give it a canvas)

function alignViewOf() {
  if (alignView === undefined) {
    try {
      alignView = new AlignView(alignFigure.querySelector('canvas'));
    } catch (err) {
      report(err);
      alignView = null;
    }
  }
  return alignView;
}

/** Forgets the alignment (a side's spheres changed); a running one is checked when it answers. */
function clearAlignment() {
  if (alignment.state === 'running') return;
  alignment = noAlignment();
  alignPanel.clear();
  alignFigure.hidden = true;
  alignView?.setPairs([]);
}

/** The reason of a failed request, without the worker's prefix. */
const reasonOf = (err) => (err instanceof Error ? err.message : String(err)).replace(/^worker: /, '');

/**
 * Makes a side's spheres if it has none (Align and Morph need both), telling `progress(stage,
 * fraction)`; throws why when they fail.
 */
async function ensureSpheres(side, progress) {
  const s = sides[side];
  if (s.sphere.state === 'ready') return;
  progress('', 0);
  parameterize(side, progress);
  await s.queue; // also when they were already being made
  if (s.sphere.state !== 'ready') throw new Error(`the spheres of ${side} are not available${s.sphere.reason ? `: ${s.sphere.reason}` : ''}`);
}

/**
 * Stages 3–4 with `options` {alpha, beta, piecewise}: makes the spheres a side lacks, then asks the
 * core to merge and align them by the current pairs, with progress. The result replaces the last
 * one; a refusal of the pairs is shown next to the pair list as the pairs check shows it, and any
 * failure (a fold the exact alignment cannot avoid, say) in the Align panel. Nothing the person
 * made changes.
 */
async function align(options) {
  if (alignment.state === 'running' || !bothSegmented()) return;
  const pairs = pairing.toJSON();
  alignment = { ...noAlignment(), state: 'running' };
  alignPanel.running();
  alignFigure.hidden = true;
  updateButtons();
  let next;
  try {
    for (const side of SIDES) {
      await ensureSpheres(side, (stage, f) => alignPanel.showProgress(`spheres of ${side} first${stage ? ` (${stage})` : ''}`, f));
    }
    const params = { A: sides.A.sphere.param, B: sides.B.sphere.param };
    const answer = await client.align(pairs, options, (stage, f) => alignPanel.showProgress(stage, f));
    if (SIDES.some((side) => sides[side].sphere.param !== params[side])) {
      next = { ...noAlignment(), state: 'failed', reason: 'a character or its spheres changed meanwhile: align again' };
    } else if (!answer.ok) {
      pairsList.showCheck({ state: 'refused', message: answer.error, pair: answer.pair ?? -1 });
      next = { ...noAlignment(), state: 'failed', reason: answer.error };
    } else {
      next = { ...noAlignment(), state: 'ready', result: answer, params };
    }
  } catch (err) {
    next = { ...noAlignment(), state: 'failed', reason: reasonOf(err) };
  }
  alignment = next;
  if (next.state === 'ready') {
    alignPanel.done(next.result.align);
    showSphereStrip();
    alignFigure.hidden = false; // the view's canvas gets its size before its first frame
    alignViewOf()?.setPairs(next.result.spheres);
    // The first pair below the root shows a boundary between two spheres on both sides.
    const child = next.result.align.spheres.findIndex((x) => x.parent_a !== null);
    showAlignedPair(child >= 0 ? child : 0);
  } else {
    alignPanel.failed(next.reason);
  }
  updateButtons();
}

/** Shows aligned pair i in the view, in the phase chosen (before or after the exact alignment). */
function showAlignedPair(i) {
  if (alignment.state !== 'ready') return;
  const { align: figures } = alignment.result;
  const pair = i >= 0 && i < figures.spheres.length ? i : -1;
  const phase = alignPanel.phase();
  alignment.shown = pair;
  try {
    alignViewOf()?.show(pair, phase);
    alignPanel.pick(pair, figures.spheres[pair], phase);
  } catch (err) {
    report(err);
  }
}

/** The segment under the pointer in the view (or null): a label names its joint. */
function hoverSegment(hit) {
  for (const side of SIDES) {
    const { seg } = sides[side];
    const hovered = hit && hit.side === side ? hit.segment : -1;
    if (seg.hovered !== hovered) {
      seg.hovered = hovered;
      if (seg.state === 'ready') panels[side].segmentTree.setHighlighted(seg.previewed >= 0 ? seg.previewed : seg.pinned, hovered);
    }
  }
  const segment = hit && sides[hit.side].seg.info?.segments[hit.segment];
  if (!segment) {
    segmentLabel.hidden = true;
    return;
  }
  const rect = viewport.getBoundingClientRect();
  segmentLabel.textContent = segment.joint;
  segmentLabel.dataset.side = hit.side;
  segmentLabel.style.left = `${hit.x - rect.left}px`;
  segmentLabel.style.top = `${hit.y - rect.top}px`;
  segmentLabel.hidden = false;
}

function setClip(side, i) {
  const s = sides[side];
  if (!s.view) return;
  s.clip = i;
  s.view.setClip(i);
  viewer?.redraw();
}

// ---- morph -------------------------------------------------------------------------------

/** Runs `f` on the morph view, if there is one, and redraws. */
function withMorphView(f) {
  if (!viewer?.morph) return;
  try {
    f(viewer.morph);
  } catch (err) {
    report(err);
  }
  viewer.redraw();
}

/**
 * Stages 3–5 with the Align panel's α, β and piece-wise and `simplify`: makes the spheres a side
 * lacks, then asks the core to align by the current pairs and build the morph, one progress bar
 * per stage; then plays it. A refusal of the pairs shows next to the pair list; any failure says
 * why in the Morph panel, and a morph already playing keeps playing.
 */
async function runMorph({ simplify }) {
  if (morph.state === 'running' || !bothSegmented()) return;
  let options;
  try {
    options = { ...alignPanel.options(), simplify };
  } catch (err) {
    morphPanel.fail(err.message);
    return;
  }
  const pairs = pairing.toJSON();
  const previous = morph;
  morph = { ...previous, state: 'running' };
  morphPanel.running(morphStages(simplify));
  updateButtons();
  try {
    for (const side of SIDES) await ensureSpheres(side, (stage, f) => morphPanel.progress(`spheres of ${side}`, f));
    const params = { A: sides.A.sphere.param, B: sides.B.sphere.param };
    const answer = await client.morph(pairs, options, (stage, f) => morphPanel.progress(stage, f));
    if (SIDES.some((side) => sides[side].sphere.param !== params[side])) {
      throw new Error('a character or its spheres changed meanwhile: morph again');
    }
    if (!answer.ok) {
      pairsList.showCheck({ state: 'refused', message: answer.error, pair: answer.pair ?? -1 });
      throw new Error(answer.error);
    }
    morphPanel.progress('display', 0);
    const clips = { A: sides.A.clip, B: sides.B.clip };
    await showMorph(answer.glb, `${sides.A.name} → ${sides.B.name}`, answer.morph, clips);
  } catch (err) {
    morph = { ...previous, state: previous.state === 'ready' ? 'ready' : 'failed', reason: reasonOf(err) };
    morphPanel.fail(reasonOf(err));
  }
  updateButtons();
}

/**
 * Plays a morph GLB: reads it (morph-file.js), puts its view in the centre with the panel's
 * settings, and keeps the bytes for Save. Throws what is wrong with the file; the morph shown
 * before then stays.
 */
async function showMorph(bytes, name, figures, clips = { A: 0, B: 0 }) {
  if (!viewer) throw new Error(`${NAME}: the morph cannot be shown without WebGL`);
  const read = await readMorph(bytes.slice(0), name);
  const fit = (i, n) => (i >= 0 && i < n ? i : n > 0 ? 0 : -1);
  const chosen = { A: fit(clips.A, read.a.animations.length), B: fit(clips.B, read.b.animations.length) };
  const view = new MorphView(read, { height: DISPLAY_HEIGHT, x: 0, clipA: chosen.A, clipB: chosen.B });
  const settings = morphPanel.values();
  view.setShape(settings.shape);
  view.setTexture(settings.texture);
  view.setChecker(settings.checker);
  view.setUserScale(settings.scale);
  view.setShown(settings.shown);
  viewer.setMorph(view);
  viewer.showMorph(true);
  morph = { state: 'ready', figures, bytes, name, reason: '' };
  const triangles = figures?.common_triangles ?? read.info.commonTriangles;
  morphPanel.done(figures ? describeMorph(figures) : `${name}: a morph of ${triangles} common triangles`, view.clipNames(), chosen);
}

/** Opens a morph GLB from disk (Save's, or `spheremorph morph -o`'s) and plays it. */
async function openMorph(file) {
  try {
    const data = await readFile(file);
    await showMorph(data.bytes, data.name, null);
  } catch (err) {
    morphPanel.fail(reasonOf(err));
    report(err);
  }
  updateButtons();
}

/** Downloads the morph being shown as a GLB. */
function saveMorph() {
  if (!morph.bytes) return;
  const url = URL.createObjectURL(new Blob([morph.bytes], { type: 'model/gltf-binary' }));
  const link = document.createElement('a');
  link.href = url;
  link.download = `${morph.name.replace(/\.(glb|gltf)\b/g, '').replace(/[^\w.-]+/g, '-').replace(/^-+|-+$/g, '') || 'morph'}.morph.glb`;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

if (viewer) {
  // The sweep of u while they walk (B to A and back), and the frame time, once a second.
  viewer.morphDriver = (dt) => {
    if (sweep.on) {
      sweep.time = (sweep.time + dt) % SWEEP_PERIOD;
      morphPanel.setShape(0.5 - 0.5 * Math.cos((2 * Math.PI * sweep.time) / SWEEP_PERIOD));
    }
    sweep.shownAt += dt;
    if (sweep.shownAt >= 1) {
      sweep.shownAt = 0;
      morphPanel.showFrameTime(viewer.morph.frameMs, morph.figures?.common_triangles ?? viewer.morph.morph.info.commonTriangles);
    }
  };
}

// ---- selection and pairs -----------------------------------------------------------------

function select(side, joint) {
  const s = sides[side];
  if (!s.summary) return;
  const reason = unpairable(side, jointName(side, joint));
  if (reason) {
    notice.textContent = reason; // not selected: only joints that own a segment can be paired
    return;
  }
  notice.textContent = '';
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
    replacePairs(suggestion);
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
  if (document.activeElement !== pairsText) pairsText.value = JSON.stringify(pairing.toJSON());
  viewer?.redraw();
  writeUrl();
}

/** The setup into the hash (not while a link is being applied, nor before both sides show). */
function writeUrl() {
  if (restoring || !bothLoaded()) return;
  const settings = { ...alignPanel.settings(), simplify: morphPanel.simplify.checked };
  writeUrlState({ sources: { A: sides.A.source, B: sides.B.source }, pairs: pairing.toJSON(), settings, defaults: DEFAULT_SETTINGS });
}
pairing.onChange(() => {
  refresh();
  checkPairs();
});

// ---- the URL -----------------------------------------------------------------------------

/** Brings the page to the setup a URL describes (on start, and when the hash is edited). */
async function restore(initial) {
  restoring = true;
  const wanted = readUrlState();
  reportAll(wanted.problems);
  // A link without a setting means its default: the page writes only the ones that differ.
  const settings = { ...DEFAULT_SETTINGS, ...wanted.settings };
  alignPanel.applySettings(settings);
  morphPanel.simplify.checked = settings.simplify;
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
  if (wanted.pairs && bothLoaded()) replacePairs(wanted.pairs);
  restoring = false;
  refresh();
}

window.addEventListener('hashchange', () => restore(false));
restore(true);

// ---- test hook (Playwright reads state and where bones are; it acts through real clicks) ----

window.__spheremorph = {
  state() {
    const side = (s, name) => ({
      source: s.source,
      name: s.name,
      joints: s.summary ? s.summary.skeleton.map((j) => j.name) : [],
      clips: s.summary ? s.summary.clips.map((c) => c.name) : [],
      clip: s.clip,
      selected: s.selected >= 0 ? s.summary.skeleton[s.selected].name : null,
      segments: {
        state: s.seg.state,
        reason: s.seg.reason,
        joints: s.seg.info ? s.seg.info.segments.map((x) => x.joint) : [],
        highlighted: s.view?.segments?.highlighted ?? -1,
        shown: Boolean(s.view?.segments?.mesh.visible),
      },
      spheres: {
        state: s.sphere.state,
        reason: s.sphere.reason,
        joints: s.sphere.param ? s.sphere.param.spheres.map((x) => x.joint) : [],
        inverted: s.sphere.param?.inverted ?? null,
        shown: s.sphere.state === 'ready' ? (sphereViews[name]?.shown ?? -1) : -1,
        // The shown sphere's own triangles by Eq. 7.2: below −½, within ±½, above ½.
        shownDistortion: distortionClasses(sphereViews[name]?.spheres[sphereViews[name]?.shown]?.areaDistortion),
        distortionShown: Boolean(s.view?.distortion?.mesh.visible),
      },
    });
    return {
      coreReady,
      idle: pendingLoads === 0 && !restoring,
      morph: {
        state: morph.state,
        reason: morph.reason,
        figures: morph.figures,
        name: morph.name,
        viewShown: Boolean(viewer?.morphShown),
        shown: viewer?.morph?.shown ?? null,
        shape: viewer?.morph?.shape ?? null,
        texture: viewer?.morph?.texture ?? null,
        phase: viewer?.morph?.phase ?? null,
        frameMs: viewer?.morph?.frameMs ?? null,
        clips: viewer?.morph ? { A: viewer.morph.clips.A?.index ?? -1, B: viewer.morph.clips.B?.index ?? -1 } : null,
      },
      align: {
        state: alignment.state,
        reason: alignment.reason,
        result: alignment.result?.align ?? null,
        shown: alignment.shown,
        phase: alignPanel.phase(),
      },
      notice: notice.textContent,
      A: side(sides.A, 'A'),
      B: side(sides.B, 'B'),
      pairs: pairing.toJSON().pairs,
      pairCheck: pairsList.check,
      errors: [...document.querySelectorAll('#errors .error span')].map((e) => e.textContent),
    };
  },
  /**
   * Points of a side's shown segment overlay to hover, in page coordinates, where the view's
   * raycast finds that very segment: [{segment, joint, x, y, clickable}] (at most one per
   * segment; clickable: a click there picks no bone, so it picks the segment).
   */
  segmentScreenPoints(side) {
    const { view, seg } = sides[side];
    if (!viewer || !view?.segments || seg.state !== 'ready') return [];
    const out = [];
    seg.info.segments.forEach((segment, i) => {
      const screen = viewer.project(view.segments.pointsOf(i)).filter((p) => {
        if (!p.visible) return false;
        const hit = viewer.segmentAt(p.x, p.y);
        return hit && hit.side === side && hit.segment === i;
      });
      // Prefer a point where a click picks the segment, not a bone.
      const clickable = screen.find((p) => viewer.bonesAt(p.x, p.y).length === 0);
      const found = clickable ?? screen[0];
      if (found) out.push({ segment: i, joint: segment.joint, x: found.x, y: found.y, clickable: Boolean(clickable) });
    });
    return out;
  },
  /**
   * How well a side's overlay sits on its textured mesh in the current pose: the world bounding
   * boxes of both (posed, vertex-exact), {overlay: [min, max], textured: [min, max]}.
   */
  overlayBounds(side) {
    return sides[side].view?.segmentBounds() ?? null;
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
