// The joint tree of one side: an indented list of the skeleton's joints, in depth-first order.
// Clicking an entry selects that joint; entries show the pair colour and the selection.
// Joint names come from files: they are set with textContent only.

import { element } from './dom.js';

export class JointTree {
  /**
   * @param {HTMLElement} list      the <ul> to fill
   * @param {(joint: number) => void} onSelect
   */
  constructor(list, onSelect) {
    this.list = list;
    this.onSelect = onSelect;
    this.items = [];
    list.addEventListener('click', (event) => {
      const item = event.target.closest('[data-joint]');
      if (item && list.contains(item)) this.onSelect(Number(item.dataset.joint));
    });
  }

  /** skeleton: [{name, parent}] (the summary's); main: the main root's joint index. */
  setSkeleton(skeleton, main = -1) {
    const children = skeleton.map(() => []);
    const roots = [];
    skeleton.forEach((joint, j) => (joint.parent >= 0 ? children[joint.parent].push(j) : roots.push(j)));
    // Main root first, then the other roots, each subtree depth first.
    roots.sort((a, b) => (b === main) - (a === main));
    this.items = new Array(skeleton.length);
    const fragment = document.createDocumentFragment();
    const stack = roots.map((j) => [j, 0]).reverse();
    while (stack.length) {
      const [j, depth] = stack.pop();
      const item = element('li');
      item.setAttribute('role', 'treeitem');
      item.setAttribute('aria-level', String(depth + 1));
      item.setAttribute('aria-selected', 'false');
      item.dataset.joint = String(j);
      item.style.setProperty('--depth', String(depth));
      const swatch = element('span', 'swatch');
      const label = element('span', 'joint-name', skeleton[j].name);
      item.append(swatch, label);
      item.title = skeleton[j].name;
      fragment.append(item);
      this.items[j] = item;
      for (let k = children[j].length - 1; k >= 0; k--) stack.push([children[j][k], depth + 1]);
    }
    this.list.replaceChildren(fragment);
  }

  /**
   * Marks joints that cannot be paired (still listed, look disabled): reasons is a Map(joint ->
   * text), shown as the entry's tooltip; an empty map enables all.
   */
  setUnpairable(reasons) {
    this.items.forEach((item, j) => {
      if (!item) return;
      const reason = reasons.get(j);
      item.classList.toggle('no-segment', Boolean(reason));
      if (reason) item.setAttribute('aria-disabled', 'true');
      else item.removeAttribute('aria-disabled');
      item.title = reason || item.querySelector('.joint-name').textContent;
    });
  }

  /** colours: Map(joint -> CSS colour) of paired joints; selected: joint index or -1. */
  setMarks(colours, selected) {
    this.items.forEach((item, j) => {
      if (!item) return;
      const colour = colours.get(j);
      item.classList.toggle('paired', Boolean(colour));
      item.style.setProperty('--pair-colour', colour ?? 'transparent');
      const isSelected = j === selected;
      item.classList.toggle('selected', isSelected);
      item.setAttribute('aria-selected', String(isSelected));
    });
    if (selected >= 0) this.items[selected]?.scrollIntoView({ block: 'nearest' });
  }

  clear() {
    this.items = [];
    this.list.replaceChildren();
  }
}
