// What a side's segmentation (the core's `segment` answer) means for the page: which joints own
// a segment, why a joint owns none, and each segment's colour. Pure functions, no DOM or three.js.

const NAME = 'segmentation';

/** A distinct colour for segment i: golden-angle hues, alternating lightness. Returns [r, g, b] in [0, 1]. */
export function segmentRgb(i) {
  const h = (i * 137.508 + 200) % 360;
  const s = 0.7;
  const l = i % 2 ? 0.5 : 0.62;
  const a = s * Math.min(l, 1 - l);
  const f = (n) => {
    const k = (n + h / 30) % 12;
    return l - a * Math.max(-1, Math.min(k - 3, 9 - k, 1));
  };
  return [f(0), f(8), f(4)];
}

/** The same colour as a CSS hex string. */
export function segmentCss(i) {
  return `#${segmentRgb(i).map((c) => Math.round(c * 255).toString(16).padStart(2, '0')).join('')}`;
}

/**
 * Reads a segmentation: {segments, owner: Map(joint name -> segment index), reasonFor(name)}.
 * Throws (with this module's name) when it is not shaped like the core's answer.
 */
export function readSegmentation(segmentation) {
  if (!segmentation || !Array.isArray(segmentation.segments)) {
    throw new Error(`${NAME}: the core's segmentation has no segments list`);
  }
  const segments = segmentation.segments;
  const owner = new Map();
  const containedIn = new Map(); // joint name -> the joint whose segment counts its weight
  segments.forEach((segment, i) => {
    if (typeof segment.joint !== 'string') throw new Error(`${NAME}: segment ${i} names no joint`);
    owner.set(segment.joint, i);
    for (const name of segment.contracted ?? segment.contracted_joints ?? []) {
      if (name !== segment.joint) containedIn.set(name, segment.joint);
    }
  });
  // Notes like "joint X merged into Y: <why>" say where a joint went and why.
  const noted = new Map();
  for (const note of segmentation.notes ?? []) {
    const match = /^joint (.+?) merged into (.+?)(?:: (.*))?$/.exec(String(note));
    if (match) noted.set(match[1], { into: match[2], why: match[3] ?? '' });
  }
  const reasonFor = (name) => {
    if (owner.has(name)) return '';
    const into = containedIn.get(name) ?? noted.get(name)?.into;
    const why = noted.get(name)?.why;
    if (into) return `${name} owns no segment: its weight is counted in ${into}'s segment${why ? `; ${why}` : ''}`;
    return `${name} owns no segment: no part of the surface is weighted to it enough to make one`;
  };
  return { segments, owner, reasonFor };
}
