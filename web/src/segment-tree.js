// The segment tree of one side: the segmentation's segments indented by their parent joint, each
// with its colour swatch and triangle count. Hovering an entry previews it, clicking pins it.
// Joint names come from files: they are set with textContent only.
import { segmentCss } from './segmentation.js';
import { element } from './dom.js';

export class SegmentTree {
  /**
   * @param {HTMLElement} list  the <ul> to fill
   * @param {object} handlers   {onHover(segment or -1), onClick(segment)}
   */
  constructor(list, { onHover = () => {}, onClick = () => {} } = {}) {
    this.list = list;
    this.items = [];
    const entryOf = (event) => {
      const item = event.target.closest?.('[data-segment]');
      return item && list.contains(item) ? Number(item.dataset.segment) : -1;
    };
    list.addEventListener('click', (event) => {
      const i = entryOf(event);
      if (i >= 0) onClick(i);
    });
    list.addEventListener('mouseover', (event) => onHover(entryOf(event)));
    list.addEventListener('mouseleave', () => onHover(-1));
  }

  /** segments: the segmentation's [{joint, parent_joint, triangles, type}]. */
  setSegments(segments) {
    const index = new Map(segments.map((s, i) => [s.joint, i]));
    const children = segments.map(() => []);
    const roots = [];
    segments.forEach((s, i) => {
      const parent = s.parent_joint === null || s.parent_joint === undefined ? -1 : (index.get(s.parent_joint) ?? -1);
      (parent >= 0 && parent !== i ? children[parent] : roots).push(i);
    });
    this.items = new Array(segments.length);
    const fragment = document.createDocumentFragment();
    const seen = new Set();
    const stack = roots.map((i) => [i, 0]).reverse();
    while (stack.length) {
      const [i, depth] = stack.pop();
      if (seen.has(i)) continue; // a malformed tree must not loop
      seen.add(i);
      const s = segments[i];
      const item = element('li');
      item.setAttribute('role', 'treeitem');
      item.setAttribute('aria-level', String(depth + 1));
      item.dataset.segment = String(i);
      item.dataset.joint = s.joint;
      if (s.parent_joint) item.dataset.parent = s.parent_joint;
      item.style.setProperty('--depth', String(depth));
      item.style.setProperty('--segment-colour', segmentCss(i));
      const swatch = element('span', 'swatch segment-swatch');
      const label = element('span', 'joint-name', s.joint);
      const count = element('span', 'triangle-count', String(s.triangles));
      item.append(swatch, label, count);
      item.title = `${s.joint}: ${s.triangles} triangles, ${s.type}${s.parent_joint ? `, under ${s.parent_joint}` : ''}`;
      fragment.append(item);
      this.items[i] = item;
      for (let k = children[i].length - 1; k >= 0; k--) stack.push([children[i][k], depth + 1]);
    }
    this.list.replaceChildren(fragment);
  }

  /** Marks the highlighted segment (-1: none) and the one under the pointer in the view. */
  setHighlighted(highlighted, hovered = -1) {
    this.items.forEach((item, i) => {
      item?.classList.toggle('highlighted', i === highlighted);
      item?.classList.toggle('hovered', i === hovered);
    });
  }

  clear() {
    this.items = [];
    this.list.replaceChildren();
  }
}
