// The stages 3–4 controls: the Align button with α, β and the piece-wise baseline, the progress
// line ("merge A", "merge B", "align"), the result's figures or the reason it failed, the list of
// aligned pairs to pick one from, and the before/after choice of the pair's view. Text is set with
// textContent only; options are validated here, once.
import { ALIGN_COLOURS } from './align-view.js';
import { TaskStatus } from './dom.js';

const NAME = 'align-panel';
const rad = (x) => `${x.toExponential(1)} rad`;
const degrees = (x) => `${((180 * x) / Math.PI).toFixed(1)}°`;

/** The totals of an alignment (the core's `align` answer) in one line. */
export function describeAlignment(align) {
  return `${align.mode} (α ${align.alpha}, β ${align.beta}) · ${align.major_spheres} major spheres · inverted after ` +
    `merge: ${align.inverted_after_merge}, after alignment: ${align.inverted_after_alignment} · boundary gap ` +
    `${rad(align.boundary_gap_max)} · ${align.seconds.toFixed(2)} s`;
}

/** One aligned pair's figures (an entry of the answer's `spheres`) in one line. */
export function describePair(sphere) {
  const angle = sphere.bone_axis_determined ? ` · bone-axis angle ${degrees(sphere.bone_axis_angle)}` : '';
  return `${sphere.joint_a} / ${sphere.joint_b}: cost ${sphere.cost.toExponential(2)}${angle} · RBF max ` +
    `${sphere.rbf_max_displacement.toFixed(3)} rad`;
}

/** Reads and checks the options {alpha, beta, piecewise}; throws the first problem. */
function readOptions(alpha, beta, piecewise) {
  const out = { alpha: Number(alpha.value), beta: Number(beta.value), piecewise: piecewise.checked };
  for (const [name, input] of [['α', alpha], ['β', beta]]) {
    const value = Number(input.value);
    if (input.value.trim() === '' || !Number.isFinite(value) || value < 0) {
      throw new Error(`${NAME}: ${name} must be a number >= 0, not "${input.value}"`);
    }
  }
  return out;
}

export class AlignPanel {
  /**
   * @param {HTMLElement} root  the .align-panel
   * @param {HTMLElement} figure  the #align-figure (its phase choice and caption)
   * @param {object} handlers
   * @param {(options: {alpha, beta, piecewise}) => void} handlers.onRun  Align was pressed
   * @param {(pair: number) => void} handlers.onPick  a pair of the result was picked
   * @param {(phase: 'before'|'after') => void} handlers.onPhase  before/after was chosen
   */
  constructor(root, figure, { onRun, onPick, onPhase }) {
    const $ = (selector) => root.querySelector(selector);
    this.button = $('.align-button');
    this.alpha = $('.align-alpha');
    this.beta = $('.align-beta');
    this.piecewise = $('.align-piecewise');
    this.task = new TaskStatus($('.align-status'), $('.align-progress'));
    this.list = $('.align-pairs');
    this.caption = figure.querySelector('figcaption .align-caption');
    this.phases = [...figure.querySelectorAll('input[name="align-phase"]')];
    this.picked = -1;
    this.button.addEventListener('click', () => {
      let options;
      try {
        options = readOptions(this.alpha, this.beta, this.piecewise);
      } catch (err) {
        this.failed(err.message);
        return;
      }
      onRun(options);
    });
    this.list.addEventListener('click', (event) => {
      const item = event.target.closest('[data-pair]');
      if (item) onPick(Number(item.dataset.pair));
    });
    for (const input of this.phases) input.addEventListener('change', () => input.checked && onPhase(input.value));
    for (const side of ['A', 'B']) {
      for (const [part, colour] of Object.entries(ALIGN_COLOURS[side])) {
        figure.querySelector(`.swatch[data-side="${side}"][data-part="${part}"]`).style.background = colour;
      }
    }
    this.clear();
  }

  /** The options {alpha, beta, piecewise} as they are set; throws the first problem. */
  options() {
    return readOptions(this.alpha, this.beta, this.piecewise);
  }

  /** The settings {alpha, beta, piecewise} as they are set, unchecked (for the link). */
  settings() {
    return { alpha: Number(this.alpha.value), beta: Number(this.beta.value), piecewise: this.piecewise.checked };
  }

  /** The settings {alpha, beta, piecewise} as the page starts with them (its inputs' defaults). */
  defaultSettings() {
    return { alpha: Number(this.alpha.defaultValue), beta: Number(this.beta.defaultValue), piecewise: this.piecewise.defaultChecked };
  }

  /** Sets those of {alpha, beta, piecewise} that are given (a link being opened). */
  applySettings({ alpha, beta, piecewise }) {
    if (alpha !== undefined) this.alpha.value = String(alpha);
    if (beta !== undefined) this.beta.value = String(beta);
    if (piecewise !== undefined) this.piecewise.checked = piecewise;
  }

  /** Calls `handler` whenever α, β or piece-wise is changed by hand. */
  onSettingsChange(handler) {
    for (const input of [this.alpha, this.beta, this.piecewise]) input.addEventListener('change', handler);
  }

  /** Whether Align may be pressed. */
  setEnabled(enabled) {
    this.button.disabled = !enabled;
  }

  /** The chosen phase of the view: 'before' or 'after'. */
  phase() {
    return this.phases.find((input) => input.checked)?.value ?? 'after';
  }

  /** No alignment (yet, or no longer: a side changed). */
  clear() {
    this.task.set('none');
    this.showPairs([]);
  }

  /** The request is on its way (the sides' spheres may be made first). */
  running() {
    this.task.set('running');
    this.showPairs([]);
  }

  /** stage: the core's ("merge A", "merge B", "align") or the spheres being made first. */
  showProgress(stage, fraction) {
    this.task.show(stage, fraction);
  }

  /** The result: its totals, and its pairs to pick from. */
  done(align) {
    this.task.set('ready', describeAlignment(align));
    this.showPairs(align.spheres);
  }

  /** Alignment refused or failed: the reason, in the page. */
  failed(reason) {
    this.task.set('failed', `alignment failed: ${reason}`);
    this.showPairs([]);
  }

  showPairs(spheres) {
    this.list.replaceChildren(
      ...spheres.map((sphere, i) => {
        const item = document.createElement('li');
        const button = document.createElement('button');
        button.type = 'button';
        button.dataset.pair = String(i);
        button.textContent = describePair(sphere);
        item.append(button);
        return item;
      }),
    );
    this.picked = -1;
  }

  /** Marks pair i as the one shown, and says in the figure which it is and in which phase. */
  pick(i, sphere, phase) {
    this.picked = i;
    for (const button of this.list.querySelectorAll('[data-pair]')) {
      button.setAttribute('aria-current', String(Number(button.dataset.pair) === i));
    }
    for (const input of this.phases) input.checked = input.value === phase;
    this.caption.textContent = sphere
      ? `${sphere.joint_a} / ${sphere.joint_b}, ${phase === 'before' ? 'before the exact alignment (rigid only)' : `after the exact alignment: boundary gap ${rad(sphere.boundary_gap)}`}`
      : '';
  }
}

