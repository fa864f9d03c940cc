// The morph's material (reference §8.1, Eq. 8.1): A's own three.js material, extended in its
// shader so that one skinned common mesh shows v(u) = u·v_A + (1 − u)·v_B.
//
// A's side is skinned by three.js as any SkinnedMesh. B's side is skinned in the same vertex
// shader from the attributes positionB, normalB, jointsB, weightsB and a texture of B's bone
// matrices (4 texels per bone, one row each), which the morph view fills every frame in A's mesh
// space (B's placement included). The shape ratio blends the positions and normals; the texture
// ratio blends the two sides' colours, each its material's colour times its texture at its own UV
// set (flat colour where a side has no texture), and their roughness, metalness and emission.
// The checkerboard mode shows each side's UV layout instead, to see stretching.
import * as THREE from 'three';

const NAME = 'morph-material';
/** Checkerboard squares per unit of UV, and the two sides' checker colours (linear RGB). */
const CHECKS = 16;

/**
 * The uniforms every morph material of one view shares (same objects, so setting one value sets
 * them all): morphShape and morphTexture (1 = A, 0 = B), morphChecker (0 or 1), boneTextureB.
 */
export function createMorphUniforms(boneTextureB) {
  return {
    morphShape: { value: 1 },
    morphTexture: { value: 1 },
    morphChecker: { value: 0 },
    boneTextureB: { value: boneTextureB },
  };
}

/** A DataTexture for n bone matrices of B: 4 RGBA float texels per bone, bone j in row j. */
export function createBoneTexture(n) {
  const texture = new THREE.DataTexture(new Float32Array(16 * Math.max(n, 1)), 4, Math.max(n, 1), THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  return texture;
}

const VERTEX_HEAD = /* glsl */ `
uniform float morphShape;
uniform highp sampler2D boneTextureB;
attribute vec3 positionB;
attribute vec3 normalB;
attribute vec4 jointsB;
attribute vec4 weightsB;
#ifdef MORPH_UV_A
varying vec2 vMorphUvA;
#endif
#ifdef MORPH_UV_B
attribute vec2 uvB;
varying vec2 vMorphUvB;
#endif
#ifdef MORPH_COLOR_B
attribute vec4 colorB;
varying vec4 vMorphColorB;
#endif
mat4 morphBoneB(const in float i) {
  int j = int(i + 0.5);
  return mat4(texelFetch(boneTextureB, ivec2(0, j), 0), texelFetch(boneTextureB, ivec2(1, j), 0),
              texelFetch(boneTextureB, ivec2(2, j), 0), texelFetch(boneTextureB, ivec2(3, j), 0));
}
`;

const VERTEX_MAIN = /* glsl */ `
  mat4 morphSkinB = weightsB.x * morphBoneB(jointsB.x) + weightsB.y * morphBoneB(jointsB.y) +
                    weightsB.z * morphBoneB(jointsB.z) + weightsB.w * morphBoneB(jointsB.w);
#ifdef MORPH_UV_A
  vMorphUvA = uv;
#endif
#ifdef MORPH_UV_B
  vMorphUvB = uvB;
#endif
#ifdef MORPH_COLOR_B
  vMorphColorB = colorB;
#endif
`;

const FRAGMENT_HEAD = /* glsl */ `
uniform float morphTexture;
uniform float morphChecker;
uniform vec3 morphColorB;
uniform float morphOpacityB;
uniform float morphRoughnessB;
uniform float morphMetalnessB;
uniform vec3 morphEmissiveB;
#ifdef MORPH_MAP_B
uniform sampler2D morphMapB;
#endif
#ifdef MORPH_UV_A
varying vec2 vMorphUvA;
#endif
#ifdef MORPH_UV_B
varying vec2 vMorphUvB;
#endif
#ifdef MORPH_COLOR_B
varying vec4 vMorphColorB;
#endif
vec4 morphChecks(const in vec2 uv, const in vec3 light, const in vec3 dark) {
  vec2 cell = floor(uv * ${CHECKS.toFixed(1)});
  return vec4(mod(cell.x + cell.y, 2.0) < 0.5 ? light : dark, 1.0);
}
`;

const FRAGMENT_COLOUR = /* glsl */ `
  vec4 morphSideA = diffuseColor;
#ifdef USE_MAP
  morphSideA *= texture2D(map, vMapUv);
#endif
#if defined( USE_COLOR_ALPHA )
  morphSideA *= vColor;
#elif defined( USE_COLOR )
  morphSideA.rgb *= vColor;
#endif
  vec4 morphSideB = vec4(morphColorB, morphOpacityB);
#ifdef MORPH_MAP_B
  morphSideB *= texture2D(morphMapB, vMorphUvB);
#endif
#ifdef MORPH_COLOR_B
  morphSideB *= vMorphColorB;
#endif
  if (morphChecker > 0.5) {
#ifdef MORPH_UV_A
    morphSideA = morphChecks(vMorphUvA, vec3(0.9, 0.45, 0.12), vec3(0.06));
#endif
#ifdef MORPH_UV_B
    morphSideB = morphChecks(vMorphUvB, vec3(0.12, 0.5, 0.9), vec3(0.06));
#endif
  }
  diffuseColor = mix(morphSideB, morphSideA, morphTexture);
`;

/** Replaces `chunk` (an #include line) in `source` by `by(chunk)`; throws when it is not there. */
function around(source, chunk, by, what) {
  const include = `#include <${chunk}>`;
  if (!source.includes(include)) throw new Error(`${NAME}: the ${what} shader has no ${include} to extend`);
  return source.replace(include, by(include));
}

/** A's colour-like factors of a material: what the texture ratio blends with B's. */
const factorsOf = (material) => ({
  color: material.color ?? new THREE.Color(1, 1, 1),
  opacity: material.opacity ?? 1,
  roughness: material.roughness ?? 1,
  metalness: material.metalness ?? 0,
  emissive: material.emissive ?? new THREE.Color(0, 0, 0),
  map: material.map ?? null,
});

/**
 * The morph material of A's material `materialA` (cloned; A's stays as it is) on a common mesh
 * part whose B side has `materialB` (a three.js material of B, or null: grey), sharing `uniforms`
 * (createMorphUniforms). `has`: {uvA, uvB, colorB}, which attributes the geometry holds.
 */
export function createMorphMaterial(materialA, materialB, uniforms, has) {
  const material = materialA.clone();
  const b = factorsOf(materialB ?? new THREE.MeshStandardMaterial({ color: '#9a9a9a' }));
  const own = {
    morphColorB: { value: b.color.clone() },
    morphOpacityB: { value: b.opacity },
    morphRoughnessB: { value: b.roughness },
    morphMetalnessB: { value: b.metalness },
    morphEmissiveB: { value: b.emissive.clone() },
    morphMapB: { value: b.map && has.uvB ? b.map : null },
  };
  material.defines = { ...(material.defines ?? {}) };
  if (has.uvA) material.defines.MORPH_UV_A = '';
  if (has.uvB) material.defines.MORPH_UV_B = '';
  if (has.colorB) material.defines.MORPH_COLOR_B = '';
  if (own.morphMapB.value) material.defines.MORPH_MAP_B = '';
  // B's material may be transparent where A's is not: the blend then needs blending on.
  if (b.opacity < 1 || materialB?.transparent) material.transparent = true;
  const normalScale = material.normalScale?.clone() ?? null;
  material.userData.morph = { normalScale, materialB };

  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms, own);
    let vs = shader.vertexShader.replace('#include <common>', `#include <common>\n${VERTEX_HEAD}`);
    vs = vs.replace('void main() {', `void main() {\n${VERTEX_MAIN}`);
    vs = around(vs, 'skinnormal_vertex', (inc) => `${inc}\n  objectNormal = normalize(mix(normalize(mat3(morphSkinB) * normalB), normalize(objectNormal), morphShape));`, 'vertex');
    vs = around(vs, 'skinning_vertex', (inc) => `${inc}\n  transformed = mix((morphSkinB * vec4(positionB, 1.0)).xyz, transformed, morphShape);`, 'vertex');
    let fs = shader.fragmentShader.replace('#include <common>', `#include <common>\n${FRAGMENT_HEAD}`);
    fs = around(fs, 'map_fragment', () => FRAGMENT_COLOUR, 'fragment');
    fs = around(fs, 'color_fragment', () => '', 'fragment'); // A's vertex colours are in morphSideA
    if (fs.includes('#include <metalnessmap_fragment>')) {
      fs = around(fs, 'metalnessmap_fragment', (inc) => `${inc}\n  roughnessFactor = mix(morphRoughnessB, roughnessFactor, morphTexture);\n  metalnessFactor = mix(morphMetalnessB, metalnessFactor, morphTexture);`, 'fragment');
    }
    if (fs.includes('#include <emissivemap_fragment>')) {
      fs = around(fs, 'emissivemap_fragment', (inc) => `${inc}\n  totalEmissiveRadiance = mix(morphEmissiveB, totalEmissiveRadiance, morphTexture);`, 'fragment');
    }
    shader.vertexShader = vs;
    shader.fragmentShader = fs;
  };
  const key = Object.keys(material.defines).filter((d) => d.startsWith('MORPH_')).sort().join(',');
  material.customProgramCacheKey = () => `spheremorph-morph:${key}`;
  return material;
}

/** Follows the texture ratio where a uniform cannot: A's normal map fades out towards B. */
export function setMorphTextureRatio(material, ratio) {
  const base = material.userData.morph?.normalScale;
  if (base && material.normalScale) material.normalScale.copy(base).multiplyScalar(ratio);
}
