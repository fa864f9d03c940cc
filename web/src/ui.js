// The page's controls: per-side panels (source, clip, progress, summary, joint tree), the pairs
// list, the error area and drag and drop. Text from files is only ever set with textContent.
import { JointTree } from './joint-tree.js';
import { SegmentTree } from './segment-tree.js';
import { BUILTINS, describeSource } from './sources.js';
import { ProgressLine, element } from './dom.js';

/** The error area: messages stay until dismissed (the newest few are kept). */
export class ErrorArea {
  constructor(element, keep = 6) {
    this.element = element;
    this.keep = keep;
  }

  show(message) {
    const entry = element('div', 'error');
    const text = element('span', '', message);
    const dismiss = element('button');
    dismiss.type = 'button';
    dismiss.textContent = '×';
    dismiss.title = 'Dismiss';
    dismiss.addEventListener('click', () => entry.remove());
    entry.append(text, dismiss);
    this.element.append(entry);
    while (this.element.children.length > this.keep) this.element.firstElementChild.remove();
  }

  clear() {
    this.element.replaceChildren();
  }
}

/** The controls of one side. */
export class SidePanel {
  /**
   * @param {HTMLElement} root  the side's <section>
   * @param {object} handlers {onBuiltin(id), onFile(File), onClip(index), onSelectJoint(joint),
   *                          onHoverSegment(segment or -1), onClickSegment(segment)}
   */
  constructor(root, { onBuiltin, onFile, onClip, onSelectJoint, onHoverSegment, onClickSegment }) {
    this.root = root;
    const $ = (selector) => root.querySelector(selector);
    this.builtin = $('.builtin-select');
    this.file = $('.file-input');
    this.sourceLabel = $('.source-label');
    this.clip = $('.clip-select');
    this.progress = new ProgressLine($('.progress'), { percent: false });
    this.summary = $('.summary');
    this.tree = new JointTree($('.joint-tree'), onSelectJoint);
    this.segmentTree = new SegmentTree($('.segment-tree'), { onHover: onHoverSegment, onClick: onClickSegment });
    this.segmentStatus = $('.segment-status');
    this.tabs = [...root.querySelectorAll('.tab')];
    this.lists = { joints: $('.joint-tree'), segments: $('.segment-tree') };
    for (const tab of this.tabs) tab.addEventListener('click', () => this.showTab(tab.dataset.tab));

    const none = new Option('(choose)', '');
    none.disabled = true;
    this.builtin.append(none, ...BUILTINS.map((b) => new Option(b.title, b.id)));
    this.builtin.addEventListener('change', () => this.builtin.value && onBuiltin(this.builtin.value));
    this.file.addEventListener('change', () => {
      const [file] = this.file.files;
      if (file) onFile(file);
      this.file.value = ''; // picking the same file again loads it again
    });
    this.clip.addEventListener('change', () => onClip(Number(this.clip.value)));
    const zone = $('.drop-zone');
    acceptDrops(zone, () => zone, onFile);
  }

  setSource(source) {
    this.builtin.value = source.startsWith('builtin:') ? source.slice(8) : '';
    this.sourceLabel.textContent = describeSource(source);
    this.sourceLabel.classList.toggle('local', source.startsWith('local:'));
  }

  /** clips: the summary's [{name, duration}]; selected: index or -1 (rest pose). */
  setClips(clips, selected) {
    const options = clips.map((clip, i) => new Option(`${clip.name} (${clip.duration.toFixed(2)} s)`, String(i)));
    this.clip.replaceChildren(new Option('(rest pose)', '-1'), ...options);
    this.clip.value = String(selected);
  }

  showProgress(stage, fraction) {
    this.progress.show(stage, fraction);
  }

  hideProgress() {
    this.progress.hide();
  }

  /** Shows the list of a tab: 'joints' or 'segments'. */
  showTab(name) {
    for (const tab of this.tabs) tab.setAttribute('aria-selected', String(tab.dataset.tab === name));
    for (const [key, list] of Object.entries(this.lists)) list.hidden = key !== name;
  }

  /**
   * The side's segmentation: state 'pending' (with a progress text), 'ready' (segments: the list)
   * or 'failed' (reason). The Segments tab lists the segments when there are some.
   */
  setSegments(state, { segments = [], reason = '' } = {}) {
    this.segmentStatus.dataset.state = state;
    const tab = this.tabs.find((t) => t.dataset.tab === 'segments');
    if (state === 'ready') {
      this.segmentStatus.textContent = `${segments.length} segments; only joints that own one can be paired`;
      this.segmentTree.setSegments(segments);
      tab.textContent = `Segments (${segments.length})`;
      tab.disabled = false;
      return;
    }
    this.segmentTree.clear();
    tab.textContent = 'Segments';
    tab.disabled = true;
    if (tab.getAttribute('aria-selected') === 'true') this.showTab('joints');
    this.segmentStatus.textContent =
      state === 'failed' ? `segments unavailable: ${reason}. Pairing on this side is not restricted.` : 'segments: computing…';
  }

  setSummary(s) {
    const parts = [
      `${s.vertices} vertices`,
      `${s.triangles} triangles`,
      `${s.joints} joints`,
      `${s.clips.length} clip${s.clips.length === 1 ? '' : 's'}`,
    ];
    if (s.pieces !== 1) parts.push(`${s.pieces} pieces`);
    if (s.holes) parts.push(`${s.holes} holes`);
    if (s.genus) parts.push(`genus ${s.genus}`);
    const title = element('strong', '', s.name);
    this.summary.replaceChildren(title, document.createTextNode(`: ${parts.join(', ')}`));
  }
}

/**
 * The list of pairs, each in its colour, removable except for the root pair, and next to it what
 * the core said of the pairing for stages 3–4: accepted, or refused with the pair and the reason
 * (that pair is marked in the list).
 */
export class PairsList {
  /**
   * @param {HTMLElement} list   the <ol> of pairs
   * @param {HTMLElement} status the line for the core's verdict
   * @param {(i: number) => void} onRemove  called with the index of the pair to remove
   */
  constructor(list, status, onRemove) {
    this.list = list;
    this.status = status;
    this.check = { state: 'none' };
    list.addEventListener('click', (event) => {
      const button = event.target.closest('button[data-pair]');
      if (button) onRemove(Number(button.dataset.pair));
    });
  }

  /** pairs: [{a, b, colour, root, kind}] */
  render(pairs) {
    this.list.replaceChildren(
      ...pairs.map((pair, i) => {
        const item = element('li', 'pair');
        item.dataset.a = pair.a;
        item.dataset.b = pair.b;
        item.style.setProperty('--pair-colour', pair.colour);
        const swatch = element('span', 'swatch');
        const a = element('span', 'pair-a', pair.a);
        const arrow = document.createTextNode(' ↔ ');
        const b = element('span', 'pair-b', pair.b);
        item.append(swatch, a, arrow, b);
        if (pair.root) {
          const note = element('span', 'root-note', ` (${pair.kind})`);
          item.append(note);
        } else {
          const remove = element('button');
          remove.type = 'button';
          remove.className = 'remove-pair';
          remove.dataset.pair = String(i);
          remove.textContent = 'Remove';
          remove.setAttribute('aria-label', `Remove pair ${pair.a} and ${pair.b}`);
          item.append(remove);
        }
        return item;
      }),
    );
    this.markRefused();
  }

  /**
   * The core's verdict on the listed pairs: {state: 'none'} (not checked: a side is not
   * segmented), 'pending', 'ok' with `pairs` (how many major pairs), 'refused' with `message`
   * and `pair` (index into the list, -1 for none), or 'failed' with `message`.
   */
  showCheck(check) {
    this.check = check;
    this.status.dataset.state = check.state;
    const text = {
      ok: () => `Valid for merging and alignment: ${check.pairs} major pair${check.pairs === 1 ? '' : 's'}`,
      refused: () => `Refused for merging and alignment: ${check.message}`,
      failed: () => `The pairs could not be checked: ${check.message}`,
      pending: () => 'Checking the pairs…',
    }[check.state];
    this.status.textContent = text ? text() : '';
    this.markRefused();
  }

  markRefused() {
    const { state, pair = -1, message = '' } = this.check;
    [...this.list.children].forEach((item, i) => {
      const refused = state === 'refused' && i === pair;
      item.classList.toggle('refused', refused);
      if (refused) {
        item.setAttribute('aria-invalid', 'true');
        item.title = message;
      } else {
        item.removeAttribute('aria-invalid');
        item.removeAttribute('title');
      }
    });
  }
}

/**
 * Makes `target` accept dropped files: onFile(file) for the first file. highlight(event) returns
 * the element to mark while dragging over (or null).
 */
export function acceptDrops(target, highlight, onFile) {
  let marked = null;
  const unmark = () => {
    marked?.classList.remove('drag-over');
    marked = null;
  };
  target.addEventListener('dragover', (event) => {
    if (!event.dataTransfer?.types.includes('Files')) return;
    event.preventDefault();
    event.stopPropagation();
    event.dataTransfer.dropEffect = 'copy';
    const element = highlight(event);
    if (element !== marked) {
      unmark();
      marked = element;
      marked?.classList.add('drag-over');
    }
  });
  target.addEventListener('dragleave', (event) => {
    if (!target.contains(event.relatedTarget)) unmark();
  });
  target.addEventListener('drop', (event) => {
    event.preventDefault();
    event.stopPropagation();
    const element = marked;
    unmark();
    const [file] = event.dataTransfer?.files ?? [];
    if (file) onFile(file, element, event);
  });
}
