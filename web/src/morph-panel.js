// The Morph controls: the Morph button and its options, one progress bar per stage of the
// pipeline, the result's figures or the reason it failed, and the playback controls — shape and
// texture ratios (linked or not), the sweep, the checkerboard, B's scale, the two clips, what the
// view shows, Save and Open. Text is set with textContent only; values are validated here, once.
import { element } from './dom.js';

const NAME = 'morph-panel';

/** The stages of a morph run in order, with simplification or without. */
export function morphStages(simplify) {
  return ['spheres of A', 'spheres of B', 'merge A', 'merge B', 'align', 'relax', 'remesh', ...(simplify ? ['simplify'] : []), 'measure', 'write', 'display'];
}

// How many triangles turn at some u, and how many of them face away from each other at the ends
// (a part turned by more than a right angle between the two characters).
const turned = (m) =>
  m.inverted_any_u === undefined ? '' : ` (${m.inverted_any_u} at some u, ${m.inverted_any_u_opposite} of them facing away at the ends)`;

/** The figures of a morph (the core's `morph` answer) in one line. */
export function describeMorph(m) {
  const simplified = m.simplify ? ` (simplified from ${m.simplify.triangles_before})` : '';
  const pct = (x) => `${(100 * x).toFixed(3)} %`;
  return `${m.mode} · common mesh ${m.common_triangles} triangles${simplified} · Hausdorff A ${pct(m.hausdorff_a)}, ` +
    `B ${pct(m.hausdorff_b)} of the diagonals · Eq. 7.3 at u = ½: ${m.size_shape_mean_u05.toFixed(3)} · inverted in ` +
    `the morph: at most ${m.inverted_morphed_max}${turned(m)} · ${m.seconds.toFixed(1)} s`;
}

export class MorphPanel {
  /**
   * @param {HTMLElement} root  the .morph-panel
   * @param {object} handlers  onRun({simplify}), onOpen(file), onSave(), onView(shown: boolean),
   *   onShown('morph'|'A'|'B'), onShape(u), onTexture(u), onSweep(on), onChecker(on), onScale(s),
   *   onClips(iA, iB)
   */
  constructor(root, handlers) {
    const $ = (selector) => root.querySelector(selector);
    this.h = handlers;
    this.button = $('.morph-button');
    this.file = $('.morph-file');
    this.simplify = $('.morph-simplify');
    this.stages = $('.morph-stages');
    this.status = $('.morph-status');
    this.controls = $('.morph-controls');
    this.show = $('.morph-show');
    this.shown = $('.morph-shown');
    this.shape = $('.morph-shape');
    this.shapeValue = $('.morph-shape-value');
    this.texture = $('.morph-texture');
    this.textureValue = $('.morph-texture-value');
    this.link = $('.morph-link');
    this.sweep = $('.morph-auto');
    this.checker = $('.morph-checker');
    this.scale = $('.morph-scale');
    this.clipA = $('.morph-clip-a');
    this.clipB = $('.morph-clip-b');
    this.frame = $('.morph-frame');
    this.rows = new Map();

    this.button.addEventListener('click', () => handlers.onRun({ simplify: this.simplify.checked }));
    this.file.addEventListener('change', () => {
      const [file] = this.file.files;
      this.file.value = '';
      if (file) handlers.onOpen(file);
    });
    $('.morph-save').addEventListener('click', () => handlers.onSave());
    this.show.addEventListener('change', () => handlers.onView(this.show.checked));
    this.shown.addEventListener('change', () => handlers.onShown(this.shown.value));
    this.shape.addEventListener('input', () => this.shapeChanged());
    this.texture.addEventListener('input', () => this.textureChanged());
    this.link.addEventListener('change', () => {
      this.texture.disabled = this.link.checked;
      if (this.link.checked) this.setTexture(Number(this.shape.value));
      else this.textureChanged();
    });
    this.sweep.addEventListener('change', () => handlers.onSweep(this.sweep.checked));
    this.checker.addEventListener('change', () => handlers.onChecker(this.checker.checked));
    this.scale.addEventListener('change', () => {
      const s = Number(this.scale.value);
      if (this.scale.value.trim() === '' || !(s >= 0.1 && s <= 10)) {
        this.fail(`${NAME}: B's scale must be a number from 0.1 to 10, not "${this.scale.value}"`, { keepControls: true });
        return;
      }
      handlers.onScale(s);
    });
    for (const select of [this.clipA, this.clipB]) {
      select.addEventListener('change', () => handlers.onClips(Number(this.clipA.value), Number(this.clipB.value)));
    }
  }

  /** The playback settings as they are: {shape, texture, checker, scale, shown}. */
  values() {
    const scale = Number(this.scale.value);
    return {
      shape: Number(this.shape.value),
      texture: Number(this.link.checked ? this.shape.value : this.texture.value),
      checker: this.checker.checked,
      scale: scale >= 0.1 && scale <= 10 ? scale : 1,
      shown: this.shown.value,
    };
  }

  /** Whether Morph may be pressed. */
  setEnabled(enabled) {
    this.button.disabled = !enabled;
  }

  /** A run begins: one row per stage, each with its bar. */
  running(stages) {
    this.status.dataset.state = 'running';
    this.status.textContent = '';
    this.rows.clear();
    this.stages.replaceChildren(
      ...stages.map((stage) => {
        const row = element('li');
        row.dataset.stage = stage;
        row.dataset.state = 'waiting';
        const bar = element('progress');
        bar.max = 1;
        bar.value = 0;
        row.append(element('span', '', stage), bar);
        this.rows.set(stage, { row, bar });
        return row;
      }),
    );
    this.stages.hidden = false;
  }

  /** Stage `stage` is at `fraction`; the stages before it are done. */
  progress(stage, fraction) {
    const at = this.rows.get(stage);
    if (!at) return;
    for (const [name, { row, bar }] of this.rows) {
      if (name === stage) break;
      row.dataset.state = 'done';
      bar.value = 1;
    }
    at.row.dataset.state = 'running';
    at.bar.value = Math.max(0, Math.min(1, fraction));
  }

  /** A morph is playing (made here or opened): its description, the controls for its clips. */
  done(text, clips, chosen) {
    for (const { row, bar } of this.rows.values()) {
      row.dataset.state = 'done';
      bar.value = 1;
    }
    this.stages.hidden = true;
    this.status.dataset.state = 'ready';
    this.status.textContent = text;
    this.controls.hidden = false;
    this.setViewShown(true);
    for (const [select, names, i] of [[this.clipA, clips.A, chosen.A], [this.clipB, clips.B, chosen.B]]) {
      select.replaceChildren(element('option', '', '(rest pose)'), ...names.map((name) => element('option', '', name)));
      [...select.options].forEach((option, k) => (option.value = String(k - 1)));
      select.value = String(i);
    }
  }

  /** The run or the opening failed: the reason. The controls of a morph still shown stay. */
  fail(reason, { keepControls = !this.controls.hidden } = {}) {
    this.stages.hidden = true;
    this.status.dataset.state = 'failed';
    this.status.textContent = `morph failed: ${reason}`;
    this.controls.hidden = !keepControls;
  }

  shapeChanged() {
    const u = Number(this.shape.value);
    this.shapeValue.textContent = u.toFixed(2);
    this.h.onShape(u);
    if (this.link.checked) this.setTexture(u);
  }

  textureChanged() {
    const u = Number(this.texture.value);
    this.textureValue.textContent = u.toFixed(2);
    this.h.onTexture(u);
  }

  /** Sets the shape ratio (the sweep moves it); the texture ratio follows when linked. */
  setShape(u) {
    this.shape.value = String(u);
    this.shapeChanged();
  }

  setTexture(u) {
    this.texture.value = String(u);
    this.textureChanged();
  }

  /** Says whether the view shows the morph (the characters otherwise). */
  setViewShown(shown) {
    this.show.checked = shown;
  }

  /** The JavaScript time per frame of the shown morph. */
  showFrameTime(ms, triangles) {
    this.frame.textContent = `JavaScript per frame: ${ms.toFixed(3)} ms (both skeletons and B's bone texture; the ${triangles} triangles are skinned on the GPU)`;
  }
}
