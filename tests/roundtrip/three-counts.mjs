// Counts what three.js sees in a glTF file, under node: welded vertices of the skinned meshes
// (positions in three's bind space, welded like the core's loader), unique bones, clips.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';


export async function threeCounts(bytes) {
  const loader = new GLTFLoader();
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const gltf = await new Promise((resolve, reject) => {
    // Images cannot be decoded under node; geometry, skins and clips are what is counted here.
    loader.register(() => ({ name: 'no-textures', loadTexture: () => Promise.resolve(new THREE.Texture()) }));
    loader.parse(buffer, '', resolve, reject);
  });
  gltf.scene.updateMatrixWorld(true);
  const points = [];
  const bones = new Set();
  gltf.scene.traverse((o) => {
    if (!o.isSkinnedMesh) return;
    o.skeleton.bones.forEach((b) => bones.add(b));
    const pos = o.geometry.getAttribute('position');
    const v = new THREE.Vector3();
    for (let i = 0; i < pos.count; i++) points.push(v.fromBufferAttribute(pos, i).applyMatrix4(o.bindMatrix).toArray());
  });
  // Where three.js draws the skinned surface at rest: the box of the skinned vertices in world space.
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  gltf.scene.traverse((o) => {
    if (!o.isSkinnedMesh) return;
    o.skeleton.update();
    const pos = o.geometry.getAttribute('position');
    for (let i = 0; i < pos.count; i++) box.expandByPoint(o.localToWorld(o.getVertexPosition(i, v)));
  });
  return { vertices: weldCount(points, 1e-5), joints: bones.size, clips: gltf.animations.length, box,
    jointNames: [...bones].map((b) => b.userData.name ?? b.name).sort() };
}

function weldCount(points, relativeTolerance) {
  if (points.length === 0) return 0;
  const lo = [...points[0]], hi = [...points[0]];
  for (const p of points) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
  const tol = relativeTolerance * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const grid = new Map();
  const reps = [];
  const key = (x, y, z) => `${x},${y},${z}`;
  for (const p of points) {
    const c = p.map((x) => Math.floor(x / tol));
    let found = false;
    for (let dx = -1; dx <= 1 && !found; dx++) for (let dy = -1; dy <= 1 && !found; dy++) for (let dz = -1; dz <= 1 && !found; dz++) {
      for (const r of grid.get(key(c[0] + dx, c[1] + dy, c[2] + dz)) ?? []) {
        if (Math.hypot(r[0] - p[0], r[1] - p[1], r[2] - p[2]) <= tol) { found = true; break; }
      }
    }
    if (!found) {
      reps.push(p);
      const k = key(...c);
      if (!grid.has(k)) grid.set(k, []);
      grid.get(k).push(p);
    }
  }
  return reps.length;
}
