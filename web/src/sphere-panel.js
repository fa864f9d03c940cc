// The stage-2 controls of one side: the Parameterize button, the progress line naming the segment
// whose sphere is being made (the core works leaf to root, one segment at a time), and the totals
// of the result (Eq. 7.2 figures, inverted triangles, time). Text is set with textContent only.
import { TaskStatus } from './dom.js';

const percent = (fraction) => `${(100 * fraction).toFixed(1)}%`;

/** The totals of a parameterization (the core's `param` answer) in one line. */
export function describeTotals(param) {
  const spheres = param.spheres.length;
  return `${spheres} sphere${spheres === 1 ? '' : 's'} · area within 2: ${percent(param.area_within_2)} · ` +
    `inverted: ${param.inverted} · ${param.seconds.toFixed(2)} s`;
}

/** One sphere's figures (an entry of the answer's `spheres`) in one line. */
export function describeSphere(sphere) {
  return `Sphere of ${sphere.joint}: ${sphere.own_triangles} triangles · area within 2: ` +
    `${percent(sphere.area_within_2)} · inverted: ${sphere.inverted}`;
}

export class SpherePanel {
  /**
   * @param {HTMLElement} root  the side's .sphere-stage
   * @param {() => void} onRun  the Parameterize button was pressed
   */
  constructor(root, onRun) {
    const $ = (selector) => root.querySelector(selector);
    this.button = $('.param-button');
    this.task = new TaskStatus($('.param-status'), $('.param-progress'));
    this.button.addEventListener('click', () => onRun());
    this.clear();
  }

  /** Whether the button may be pressed (a segmentation is ready and nothing runs). */
  setEnabled(enabled) {
    this.button.disabled = !enabled;
  }

  /** No parameterization (yet): `text` says why, if there is a reason. */
  clear(text = '') {
    this.task.set('none', text);
  }

  /** The request is on its way; the core may still be busy with an earlier one. */
  running() {
    this.task.set('running');
  }

  /** stage: the core's ("sphere <joint>"); fraction of all triangles done, in [0, 1]. */
  showProgress(stage, fraction) {
    this.task.show(stage, fraction);
  }

  done(param) {
    this.task.set('ready', describeTotals(param));
  }

  failed(reason) {
    this.task.set('failed', `spheres unavailable: ${reason}`);
  }
}
