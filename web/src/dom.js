// The DOM helpers the panels share: an element with a class and, optionally, its text, and a
// progress line.

/** Creates `<tag class="className">text</tag>`; an empty class or absent text is left out. */
export function element(tag, className = '', text) {
  const node = document.createElement(tag);
  if (className) node.className = className;
  if (text !== undefined) node.textContent = text;
  return node;
}

/**
 * A progress line: an element holding a text span and a <progress>, hidden when idle. With
 * `percent`, the text is "<stage>: N%"; otherwise the stage alone.
 */
/**
 * The status line and progress line of one piece of long work: none yet, running (with progress),
 * ready or failed, each with its text (set with textContent only).
 */
export class TaskStatus {
  /** status: the element whose data-state and text say it; progress: its ProgressLine's root. */
  constructor(status, progress) {
    this.status = status;
    this.progress = new ProgressLine(progress);
  }

  /** state: 'none' | 'running' | 'ready' | 'failed'. Running shows the progress line. */
  set(state, text = '') {
    this.status.dataset.state = state;
    this.status.textContent = text;
    if (state === 'running') this.progress.show('waiting for the core', 0);
    else this.progress.hide();
  }

  /** stage: what runs; fraction done, in [0, 1]. */
  show(stage, fraction) {
    this.progress.show(stage, fraction);
  }
}

export class ProgressLine {
  constructor(root, { percent = true } = {}) {
    this.root = root;
    this.text = root.querySelector('span');
    this.bar = root.querySelector('progress');
    this.percent = percent;
  }

  /** stage: what runs; fraction done, in [0, 1]. */
  show(stage, fraction) {
    this.root.hidden = false;
    this.text.textContent = this.percent ? `${stage}: ${Math.round(100 * fraction)}%` : stage;
    this.bar.value = fraction;
  }

  hide() {
    this.root.hidden = true;
  }
}
