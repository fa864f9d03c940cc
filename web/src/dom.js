// The one DOM helper the panels share: an element with a class and, optionally, its text.

/** Creates `<tag class="className">text</tag>`; an empty class or absent text is left out. */
export function element(tag, className = '', text) {
  const node = document.createElement(tag);
  if (className) node.className = className;
  if (text !== undefined) node.textContent = text;
  return node;
}
