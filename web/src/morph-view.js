// The morph on screen (reference §8.1–8.2): one common mesh, A's side skinned by A's clip and B's
// side by B's, the clips phase-matched (one phase, the period interpolated between the two clips'
// durations by the shape ratio), blended by Eq. 8.1 v(u) = u·v_A + (1 − u)·v_B in the vertex
// shader (morph-material.js). B is placed in A's frame by the morph's similarity, times the
// person's scale about B's feet. For comparing, the view also shows either end alone: A's side with
// A's own materials, or B itself (the GLB inside the morph) placed the same way.
//
// Per frame the JavaScript work is the two clips, both skeletons and B's bone texture; the
// vertices are skinned on the GPU. `frameMs` keeps its mean.
import * as THREE from 'three';
import { createBoneTexture, createMorphMaterial, createMorphUniforms, setMorphTextureRatio } from './morph-material.js';

const NAME = 'morph-view';
export const SHOWN = Object.freeze(['morph', 'A', 'B']);

/** The clip of a gltf by index (-1 or none: null). */
const clipOf = (gltf, i) => (i >= 0 && i < gltf.animations.length ? gltf.animations[i] : null);

/**
 * Splits a skinned mesh of A's side by B's material per triangle (materialB is constant on a
 * triangle: a common triangle lies in one triangle of B): reorders its indices into one group per
 * B material. Returns the B material indices of the groups, in order.
 */
function groupByMaterialB(geometry) {
  const index = geometry.getIndex();
  const materialB = geometry.getAttribute('materialB');
  const corners = index ? index.count : geometry.getAttribute('position').count;
  const vertexOf = (c) => (index ? index.getX(c) : c);
  const byMaterial = new Map();
  for (let t = 0; t < corners / 3; t++) {
    const m = Math.round(materialB.getX(vertexOf(3 * t)));
    if (!byMaterial.has(m)) byMaterial.set(m, []);
    byMaterial.get(m).push(t);
  }
  const order = [...byMaterial.keys()].sort((p, q) => p - q);
  const vertices = geometry.getAttribute('position').count;
  const out = vertices > 65535 ? new Uint32Array(corners) : new Uint16Array(corners);
  let at = 0;
  geometry.clearGroups();
  order.forEach((m, g) => {
    const start = at;
    for (const t of byMaterial.get(m)) for (let k = 0; k < 3; k++) out[at++] = vertexOf(3 * t + k);
    geometry.addGroup(start, at - start, g);
  });
  geometry.setIndex(new THREE.BufferAttribute(out, 1));
  return order;
}

/**
 * Where a glTF's bind space lies in its scene at rest: the root joint's rest frame (relative to
 * the scene) times its inverse bind matrix. The identity for a file whose rest pose is its bind
 * pose in scene space; a Z-up file under a rotated root node gives that rotation. The core's
 * placement maps B's bind space into A's, so the view puts it between these.
 */
function bindToScene(gltf, skinned) {
  gltf.scene.updateMatrixWorld(true);
  const { bones, boneInverses } = skinned.skeleton;
  const root = Math.max(0, bones.findIndex((bone) => !bones.includes(bone.parent)));
  const sceneInverse = gltf.scene.matrixWorld.clone().invert();
  return sceneInverse.multiply(bones[root].matrixWorld).multiply(boneInverses[root]);
}

/** The materials of B's glTF by glTF material index (from the parser's associations). */
function materialsByIndex(gltf) {
  const out = new Map();
  gltf.scene.traverse((object) => {
    const materials = Array.isArray(object.material) ? object.material : object.material ? [object.material] : [];
    for (const material of materials) {
      const index = gltf.parser.associations.get(material)?.materials;
      if (index !== undefined && !out.has(index)) out.set(index, material);
    }
  });
  return out;
}

export class MorphView {
  /**
   * @param {object} morph  readMorph's answer
   * @param {object} options {height: display height of A in scene units, x: where it stands,
   *                         clipA, clipB: clip indices (-1: rest pose)}
   */
  constructor(morph, { height = 1.8, x = 0, clipA = 0, clipB = 0 } = {}) {
    this.morph = morph;
    this.root = new THREE.Group();
    this.holder = new THREE.Group(); // scales and places A's frame
    this.root.add(this.holder);
    this.holder.add(morph.a.scene);
    this.bPlace = new THREE.Group(); // B in A's frame: the person's scale · the morph's placement
    this.bPlace.matrixAutoUpdate = false;
    this.bPlace.add(morph.b.scene);
    this.holder.add(this.bPlace);

    this.meshes = morph.meshes;
    this.bMeshes = morph.bMeshes;
    this.bSkin = morph.bMeshes[0];
    // B's scene → B's bind space → (placement) A's bind space → A's scene, at rest (no clip yet).
    this.bindToA = bindToScene(morph.a, morph.meshes[0]);
    this.sceneToBindB = bindToScene(morph.b, this.bSkin).invert();
    this.boneTexture = createBoneTexture(this.bSkin.skeleton.bones.length);
    this.uniforms = createMorphUniforms(this.boneTexture);
    this.buildMaterials();
    for (const mesh of [...this.meshes, ...this.bMeshes]) mesh.frustumCulled = false; // animated bounds are not tracked

    this.mixerA = new THREE.AnimationMixer(morph.a.scene);
    this.mixerB = new THREE.AnimationMixer(morph.b.scene);
    this.clips = { A: null, B: null };
    this.phase = 0;
    this.shape = 1;
    this.texture = 1;
    this.userScale = 1;
    this.shown = 'morph';
    this.frameMs = 0; // mean JavaScript time per update, ms
    this.frames = 0;
    this.scratch = { m: new THREE.Matrix4(), toA: new THREE.Matrix4() };

    this.fit(height, x);
    this.setClips(clipA, clipB);
    this.setShown('morph');
  }

  /** Morph materials on A's side: per mesh, one per B material of its triangles. */
  buildMaterials() {
    const bMaterials = materialsByIndex(this.morph.b);
    this.originals = new Map(); // mesh -> A's own material
    this.morphMaterials = new Map(); // mesh -> [morph material per group]
    for (const mesh of this.meshes) {
      if (Array.isArray(mesh.material)) throw new Error(`${NAME}: A's mesh ${mesh.name} has several materials`);
      const { geometry } = mesh;
      const order = groupByMaterialB(geometry);
      const has = { uvA: Boolean(geometry.getAttribute('uv')), uvB: Boolean(geometry.getAttribute('uvB')), colorB: Boolean(geometry.getAttribute('colorB')) };
      this.originals.set(mesh, mesh.material);
      this.morphMaterials.set(mesh, order.map((m) => createMorphMaterial(mesh.material, bMaterials.get(m) ?? null, this.uniforms, has)));
    }
  }

  /** Scales A's frame to `height` (A's bind pose) and stands it on y = 0 at (x, 0). */
  fit(height, x) {
    this.root.updateMatrixWorld(true);
    this.updatePlacement();
    const box = new THREE.Box3();
    for (const mesh of this.meshes) {
      mesh.skeleton.update();
      box.expandByObject(mesh, true);
    }
    const size = box.getSize(new THREE.Vector3());
    const scale = size.y > 1e-9 ? height / size.y : 1;
    this.holder.scale.setScalar(scale);
    const centre = box.getCenter(new THREE.Vector3());
    this.holder.position.set(x - centre.x * scale, -box.min.y * scale, -centre.z * scale);
    this.root.updateMatrixWorld(true);
  }

  /**
   * B's placement times the person's scale about B's feet: the bottom centre of B's placed bind
   * pose, in A's frame, stays where it is.
   */
  updatePlacement() {
    const placed = this.bindToA.clone().multiply(this.morph.placement.matrix).multiply(this.sceneToBindB);
    if (!this.feet) {
      this.bPlace.matrix.copy(placed);
      this.bPlace.updateMatrixWorld(true);
      const box = new THREE.Box3();
      const toA = this.holder.matrixWorld.clone().invert();
      for (const mesh of this.bMeshes) {
        mesh.skeleton.update();
        box.union(new THREE.Box3().setFromObject(mesh, true).applyMatrix4(toA));
      }
      this.feet = new THREE.Vector3((box.min.x + box.max.x) / 2, box.min.y, (box.min.z + box.max.z) / 2);
    }
    const s = this.userScale;
    const about = new THREE.Matrix4().makeTranslation(this.feet.x, this.feet.y, this.feet.z)
      .multiply(new THREE.Matrix4().makeScale(s, s, s))
      .multiply(new THREE.Matrix4().makeTranslation(-this.feet.x, -this.feet.y, -this.feet.z));
    this.bPlace.matrix.copy(about.multiply(placed));
    this.bPlace.matrixWorldNeedsUpdate = true;
  }

  /** The clip names of each side: {A: [...], B: [...]}. */
  clipNames() {
    return { A: this.morph.a.animations.map((c) => c.name), B: this.morph.b.animations.map((c) => c.name) };
  }

  /** Plays clip iA of A and iB of B (-1: rest pose), phase-matched from the current phase. */
  setClips(iA, iB) {
    for (const [side, mixer, gltf, i] of [['A', this.mixerA, this.morph.a, iA], ['B', this.mixerB, this.morph.b, iB]]) {
      mixer.stopAllAction();
      const clip = clipOf(gltf, i);
      this.clips[side] = clip ? { index: i, clip, action: mixer.clipAction(clip).play() } : null;
    }
    this.pose();
  }

  /** The shape ratio u (1: A's shape, 0: B's); also sets the period of the phase-matched clips. */
  setShape(u) {
    this.shape = THREE.MathUtils.clamp(u, 0, 1);
    this.uniforms.morphShape.value = this.shape;
  }

  /** The texture ratio (1: A's colours, 0: B's). */
  setTexture(u) {
    this.texture = THREE.MathUtils.clamp(u, 0, 1);
    this.uniforms.morphTexture.value = this.texture;
    for (const materials of this.morphMaterials.values()) for (const m of materials) setMorphTextureRatio(m, this.texture);
  }

  /** The checkerboard of both sides' UV layouts instead of their colours. */
  setChecker(on) {
    this.uniforms.morphChecker.value = on ? 1 : 0;
  }

  /** The person's scale of B (1: the fitted placement's). */
  setUserScale(s) {
    if (!(s > 0) || !Number.isFinite(s)) throw new Error(`${NAME}: the scale of B must be > 0, not ${s}`);
    this.userScale = s;
    this.updatePlacement();
    this.pose();
  }

  /** Shows 'morph', or one end alone: 'A' (A's side, A's materials) or 'B' (B itself, placed). */
  setShown(what) {
    if (!SHOWN.includes(what)) throw new Error(`${NAME}: cannot show ${what} (one of ${SHOWN.join(', ')})`);
    this.shown = what;
    for (const mesh of this.meshes) {
      mesh.visible = what !== 'B';
      mesh.material = what === 'morph' ? this.morphMaterials.get(mesh) : this.originals.get(mesh);
    }
    for (const mesh of this.bMeshes) mesh.visible = what === 'B';
  }

  /** The period of the phase-matched clips at the current shape ratio, in seconds (0: no clip). */
  period() {
    const dA = this.clips.A?.clip.duration ?? 0;
    const dB = this.clips.B?.clip.duration ?? 0;
    if (dA > 0 && dB > 0) return this.shape * dA + (1 - this.shape) * dB;
    return dA || dB;
  }

  /** Sets the phase in [0, 1) of both clips (for a still picture). */
  setPhase(phase) {
    this.phase = ((phase % 1) + 1) % 1;
    this.pose();
  }

  /** Advances the phase by dt seconds of the interpolated period, and poses both sides. */
  update(dt) {
    const period = this.period();
    if (dt > 0 && period > 0) this.phase = (this.phase + dt / period) % 1;
    this.pose();
  }

  /** Poses both skeletons at the phase and fills B's bone texture (timed: frameMs). */
  pose() {
    const started = performance.now();
    for (const side of ['A', 'B']) {
      const c = this.clips[side];
      if (c) c.action.time = this.phase * c.clip.duration;
    }
    this.mixerA.update(0);
    this.mixerB.update(0);
    this.root.updateMatrixWorld(true);
    for (const mesh of this.meshes) mesh.skeleton.update();
    this.fillBoneTexture();
    const ms = performance.now() - started;
    this.frames++;
    this.frameMs += (ms - this.frameMs) / Math.min(this.frames, 120);
  }

  /**
   * B's bone matrices in the space of A's mesh, as three.js would skin B's own mesh there:
   * (A's mesh world)⁻¹ · B's mesh world · bindMatrixInverse · bone world · boneInverse · bindMatrix.
   */
  fillBoneTexture() {
    const { bones, boneInverses } = this.bSkin.skeleton;
    const data = this.boneTexture.image.data;
    const { m, toA } = this.scratch;
    toA.copy(this.meshes[0].matrixWorld).invert().multiply(this.bSkin.matrixWorld).multiply(this.bSkin.bindMatrixInverse);
    for (let j = 0; j < bones.length; j++) {
      m.multiplyMatrices(toA, bones[j].matrixWorld).multiply(boneInverses[j]).multiply(this.bSkin.bindMatrix);
      m.toArray(data, 16 * j);
    }
    this.boneTexture.needsUpdate = true;
  }

  dispose() {
    this.mixerA.stopAllAction();
    this.mixerB.stopAllAction();
    this.root.removeFromParent();
    this.boneTexture.dispose();
    const materials = new Set([...this.originals.values(), ...[...this.morphMaterials.values()].flat()]);
    this.root.traverse((object) => {
      object.geometry?.dispose();
      for (const material of Array.isArray(object.material) ? object.material : object.material ? [object.material] : []) materials.add(material);
    });
    for (const material of materials) {
      for (const value of Object.values(material)) if (value?.isTexture) value.dispose();
      material.dispose();
    }
  }
}
