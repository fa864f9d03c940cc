// Picking a bone in screen space: bone j is the segment from its parent joint to joint j (a root
// is its joint's point); the picked bone is the one nearest to the pointer, within a radius.
import { Vector3 } from 'three';

/** Projects world points to CSS pixels of a canvas rectangle: [{x, y, visible}]. */
export function projectPoints(points, camera, rect) {
  const v = new Vector3();
  return points.map((p) => {
    v.copy(p).project(camera);
    return {
      x: rect.left + ((v.x + 1) / 2) * rect.width,
      y: rect.top + ((1 - v.y) / 2) * rect.height,
      visible: v.z > -1 && v.z < 1,
    };
  });
}

/** Distance from point (x, y) to the segment a-b, all in pixels. */
export function distanceToSegment(x, y, a, b) {
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.max(0, Math.min(1, ((x - a.x) * dx + (y - a.y) * dy) / len2)) : 0;
  return Math.hypot(x - (a.x + t * dx), y - (a.y + t * dy));
}

/**
 * The bones nearest to (x, y): [{joint, distance}] sorted by distance, only those within
 * `radius` pixels. `screen` comes from projectPoints, `parents[j]` is the parent joint or -1.
 */
export function bonesNear(screen, parents, x, y, radius = 12) {
  const hits = [];
  screen.forEach((s, j) => {
    if (!s.visible) return;
    const p = parents[j];
    const from = p >= 0 && screen[p].visible ? screen[p] : s;
    const distance = distanceToSegment(x, y, from, s);
    if (distance <= radius) hits.push({ joint: j, distance });
  });
  return hits.sort((a, b) => a.distance - b.distance);
}

/** A point on bone j to click it: 70% of the way from its parent joint to it (a root: its joint). */
export function clickPointOf(screen, parents, j) {
  const s = screen[j];
  const p = parents[j];
  if (p < 0) return { x: s.x, y: s.y };
  const from = screen[p];
  return { x: from.x + 0.7 * (s.x - from.x), y: from.y + 0.7 * (s.y - from.y) };
}
