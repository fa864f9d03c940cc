#include "io/gltf_save.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "common/error.h"
#include "io/gltf_buffer_writer.h"
#include "io/tinygltf_config.h"

namespace sm {
namespace {

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

Vec3f unitOr(const Vec3f& n, const Vec3f& fallback) {
  const float len = n.norm();
  return len > 1e-12f ? Vec3f(n / len) : fallback;
}

// A key that is equal for equal colours (8 bits per channel are plenty for keying).
Eigen::Index colorKey(const Vec4f& c) {
  Eigen::Index key = 0;
  for (int i = 0; i < 4; ++i)
    key = key * 4096 + static_cast<Eigen::Index>(std::clamp(c[i], 0.0f, 1.0f) * 4095.0f + 0.5f);
  return key;
}

// Writes `mesh` as a glTF mesh with one primitive per material; with `skin`, JOINTS/WEIGHTS.
int writeMesh(tinygltf::Model& model, GltfBufferWriter& writer, const Mesh& mesh, const std::string& name,
              const SkinWeights* skin, const std::vector<CornerAttribute>& extra = {}) {
  for (const CornerAttribute& e : extra)
    if (e.semantic.empty() || e.semantic[0] != '_' || e.components < 1 || e.components > 4 ||
        e.values.size() != 3 * std::size_t(mesh.triangleCount()) * e.components)
      throw InvariantError("glTF export: corner attribute '" + e.semantic + "' does not fit the mesh");
  // Corners with equal extra attributes at one vertex share an id (the key's last element).
  std::map<std::pair<int, std::vector<float>>, int> extraIds;
  std::vector<int> extraId(extra.empty() ? 0 : 3 * std::size_t(mesh.triangleCount()), 0);
  for (std::size_t c = 0; c < extraId.size(); ++c) {
    std::vector<float> values;
    for (const CornerAttribute& e : extra)
      values.insert(values.end(), e.values.begin() + c * e.components, e.values.begin() + (c + 1) * e.components);
    extraId[c] = extraIds.emplace(std::pair{mesh.triangles[c / 3][c % 3], std::move(values)}, int(extraIds.size())).first->second;
  }
  tinygltf::Mesh out;
  out.name = name;
  std::vector<int> materials = mesh.triangleMaterial;
  std::sort(materials.begin(), materials.end());
  materials.erase(std::unique(materials.begin(), materials.end()), materials.end());
  int maxInfluences = 0;
  if (skin)
    for (int v = 0; v < mesh.vertexCount(); ++v) maxInfluences = std::max(maxInfluences, skin->influenceCount(v));
  const int sets = std::max(1, (maxInfluences + 3) / 4);

  for (int material : materials) {
    // Split welded vertices again where corner attributes differ.
    std::map<std::tuple<int, float, float, float, float, float, Eigen::Index, int>, uint32_t> corner;
    std::vector<float> pos, nor, uv, col;
    std::vector<std::vector<float>> extraValues(extra.size());
    std::vector<uint32_t> indices;
    std::vector<int> sourceVertex;
    for (int t = 0; t < mesh.triangleCount(); ++t) {
      if (mesh.triangleMaterial[t] != material) continue;
      const Vec3 e1 = mesh.positions[mesh.triangles[t][1]] - mesh.positions[mesh.triangles[t][0]];
      const Vec3 e2 = mesh.positions[mesh.triangles[t][2]] - mesh.positions[mesh.triangles[t][0]];
      const Vec3f face = unitOr(e1.cross(e2).cast<float>(), Vec3f(0, 1, 0));
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[t][k];
        const Vec3f n = mesh.hasNormals() ? unitOr(mesh.cornerNormals[3 * t + k], face) : Vec3f::Zero();
        const Vec2f u = mesh.hasUVs() ? mesh.cornerUVs[3 * t + k] : Vec2f::Zero();
        // Colours split vertices too: key them by the corner that first had the colour.
        const Vec4f color = mesh.hasColors() ? mesh.cornerColors[3 * t + k] : Vec4f::Zero();
        auto key = std::make_tuple(v, n.x(), n.y(), n.z(), u.x(), u.y(),
                                   mesh.hasColors() ? colorKey(color) : Eigen::Index(0),
                                   extra.empty() ? 0 : extraId[3 * t + k]);
        auto [it, added] = corner.emplace(key, static_cast<uint32_t>(sourceVertex.size()));
        if (added) {
          sourceVertex.push_back(v);
          const Vec3& p = mesh.positions[v];
          pos.insert(pos.end(), {float(p.x()), float(p.y()), float(p.z())});
          if (mesh.hasNormals()) nor.insert(nor.end(), {n.x(), n.y(), n.z()});
          if (mesh.hasUVs()) uv.insert(uv.end(), {u.x(), u.y()});
          if (mesh.hasColors()) col.insert(col.end(), {color[0], color[1], color[2], color[3]});
          for (std::size_t e = 0; e < extra.size(); ++e) {
            const auto from = extra[e].values.begin() + (3 * t + k) * extra[e].components;
            extraValues[e].insert(extraValues[e].end(), from, from + extra[e].components);
          }
        }
        indices.push_back(it->second);
      }
    }
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = material;
    prim.attributes["POSITION"] = writer.accessor(pos, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, true);
    if (mesh.hasNormals())
      prim.attributes["NORMAL"] = writer.accessor(nor, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, false);
    if (mesh.hasUVs())
      prim.attributes["TEXCOORD_0"] = writer.accessor(uv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 2, kArrayBuffer, false);
    if (mesh.hasColors())
      prim.attributes["COLOR_0"] = writer.accessor(col, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4, kArrayBuffer, false);
    static const int kTypes[] = {0, TINYGLTF_TYPE_SCALAR, TINYGLTF_TYPE_VEC2, TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4};
    for (std::size_t e = 0; e < extra.size(); ++e) {
      const CornerAttribute& a = extra[e];
      if (a.unsignedShort) {
        std::vector<uint16_t> values(extraValues[e].begin(), extraValues[e].end());
        prim.attributes[a.semantic] =
            writer.accessor(values, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, kTypes[a.components], a.components, kArrayBuffer, false);
      } else {
        prim.attributes[a.semantic] =
            writer.accessor(extraValues[e], TINYGLTF_COMPONENT_TYPE_FLOAT, kTypes[a.components], a.components, kArrayBuffer, false);
      }
    }
    if (skin) {
      const std::size_t n = sourceVertex.size();
      for (int s = 0; s < sets; ++s) {
        std::vector<uint16_t> joints(4 * n, 0);
        std::vector<float> weights(4 * n, 0.0f);
        for (std::size_t i = 0; i < n; ++i) {
          const int v = sourceVertex[i];
          for (int k = 0; k < 4; ++k) {
            const int slot = skin->offsets[v] + 4 * s + k;
            if (slot >= skin->offsets[v + 1]) break;
            joints[4 * i + k] = static_cast<uint16_t>(skin->joints[slot]);
            weights[4 * i + k] = skin->weights[slot];
          }
        }
        if (s == 0) {
          // Normalize in float so that the stored sum is 1 to float precision.
          for (std::size_t i = 0; i < n; ++i) {
            const int v = sourceVertex[i];
            float total = 0;
            for (int k = skin->offsets[v]; k < skin->offsets[v + 1]; ++k) total += skin->weights[k];
            if (total > 0 && sets == 1) {
              float sum = 0;
              for (int k = 0; k < 4; ++k) sum += weights[4 * i + k] /= total;
              weights[4 * i] += 1.0f - sum;
            }
          }
        }
        const std::string suffix = std::to_string(s);
        prim.attributes["JOINTS_" + suffix] = writer.accessor(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, 4, kArrayBuffer, false);
        prim.attributes["WEIGHTS_" + suffix] = writer.accessor(weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4, kArrayBuffer, false);
      }
    }
    prim.indices = writer.accessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 1, kElementArrayBuffer, false);
    out.primitives.push_back(std::move(prim));
  }
  model.meshes.push_back(std::move(out));
  return static_cast<int>(model.meshes.size()) - 1;
}

void writeNodeTransform(const Transform& t, tinygltf::Node& n) {
  if (!t.translation.isZero(0)) n.translation = {t.translation.x(), t.translation.y(), t.translation.z()};
  const Quat q = t.rotation.normalized();
  if (!q.coeffs().isApprox(Quat::Identity().coeffs(), 0)) n.rotation = {q.x(), q.y(), q.z(), q.w()};
  if (!t.scale.isOnes(0)) n.scale = {t.scale.x(), t.scale.y(), t.scale.z()};
}

void writeMaterials(tinygltf::Model& model, GltfBufferWriter& writer, const Character& c) {
  for (const Image& img : c.images) {
    tinygltf::Image out;
    out.name = img.name;
    out.mimeType = img.mimeType;
    out.bufferView = writer.view(img.bytes.data(), img.bytes.size(), 0);
    model.images.push_back(std::move(out));
  }
  for (const Texture& t : c.textures) {
    tinygltf::Sampler s;
    s.magFilter = t.magFilter;
    s.minFilter = t.minFilter;
    s.wrapS = t.wrapS;
    s.wrapT = t.wrapT;
    model.samplers.push_back(s);
    tinygltf::Texture out;
    out.source = t.image;
    out.sampler = static_cast<int>(model.samplers.size()) - 1;
    model.textures.push_back(out);
  }
  bool unlit = false;
  for (const Material& m : c.materials) {
    tinygltf::Material out;
    out.name = m.name;
    out.pbrMetallicRoughness.baseColorFactor = {m.baseColorFactor[0], m.baseColorFactor[1],
                                                m.baseColorFactor[2], m.baseColorFactor[3]};
    out.pbrMetallicRoughness.baseColorTexture.index = m.baseColorTexture;
    out.pbrMetallicRoughness.metallicFactor = m.metallicFactor;
    out.pbrMetallicRoughness.roughnessFactor = m.roughnessFactor;
    out.emissiveFactor = {m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]};
    out.alphaMode = m.alphaMode;
    out.alphaCutoff = m.alphaCutoff;
    out.doubleSided = m.doubleSided;
    if (m.unlit) {
      out.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());
      unlit = true;
    }
    model.materials.push_back(std::move(out));
  }
  if (unlit) model.extensionsUsed.push_back("KHR_materials_unlit");
}

void writeAnimations(tinygltf::Model& model, GltfBufferWriter& writer, const Character& c) {
  for (const Clip& clip : c.clips) {
    tinygltf::Animation anim;
    anim.name = clip.name;
    for (const Channel& ch : clip.channels) {
      tinygltf::AnimationSampler s;
      s.input = writer.accessor(ch.times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 1, 0, true);
      const int comps = ch.components();
      s.output = writer.accessor(ch.values, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 comps == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, comps, 0, false);
      s.interpolation = ch.interpolation == Interpolation::Step          ? "STEP"
                        : ch.interpolation == Interpolation::CubicSpline ? "CUBICSPLINE"
                                                                         : "LINEAR";
      anim.samplers.push_back(s);
      tinygltf::AnimationChannel out;
      out.sampler = static_cast<int>(anim.samplers.size()) - 1;
      out.target_node = ch.node;
      out.target_path = ch.path == ChannelPath::Translation ? "translation"
                        : ch.path == ChannelPath::Rotation  ? "rotation"
                                                            : "scale";
      anim.channels.push_back(out);
    }
    model.animations.push_back(std::move(anim));
  }
}

}  // namespace

std::vector<uint8_t> saveGlb(const Character& c, const SaveOptions& options) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  GltfBufferWriter writer(model);

  // Kept nodes, same indices as Skeleton::nodes.
  const Skeleton& sk = c.skeleton;
  // An unnamed joint is paired as "#<source node index>"; writing that name keeps its pairing
  // name through a round trip, where node indices change.
  std::vector<std::string> names;
  for (const Node& n : sk.nodes) names.push_back(n.name);
  for (int j = 0; j < static_cast<int>(sk.joints.size()); ++j)
    if (names[sk.joints[j].node].empty()) names[sk.joints[j].node] = sk.jointName(j);
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const Node& n = sk.nodes[i];
    tinygltf::Node out;
    out.name = names[i];
    writeNodeTransform(n.rest, out);
    model.nodes.push_back(std::move(out));
  }
  tinygltf::Scene scene;
  for (int i = 0; i < static_cast<int>(sk.nodes.size()); ++i) {
    if (sk.nodes[i].parent >= 0) model.nodes[sk.nodes[i].parent].children.push_back(i);
    else scene.nodes.push_back(i);
  }

  writeMaterials(model, writer, c);

  // The skinned mesh, at the scene root without a transform (bind space = world space).
  tinygltf::Skin skin;
  std::vector<float> ibm;
  for (const Joint& j : sk.joints) {
    skin.joints.push_back(j.node);
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row) ibm.push_back(static_cast<float>(j.inverseBind(row, col)));
  }
  skin.inverseBindMatrices = writer.accessor(ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 16, 0, false);
  model.skins.push_back(skin);
  tinygltf::Node meshNode;
  meshNode.name = c.name.empty() ? "Character" : c.name;
  meshNode.mesh = writeMesh(model, writer, c.mesh, meshNode.name, &c.skin, options.cornerAttributes);
  meshNode.skin = 0;
  model.nodes.push_back(std::move(meshNode));
  scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);

  if (options.accessories)
    for (const Accessory& a : c.accessories)
      if (a.mesh.triangleCount() > 0 && a.node >= 0)
        model.nodes[a.node].mesh = writeMesh(model, writer, a.mesh, a.name, nullptr);

  writeAnimations(model, writer, c);
  if (!options.extras.empty() || !options.attachments.empty()) {
    tinygltf::Value::Object ours;
    for (const auto& [key, value] : options.extras) ours[key] = tinygltf::Value(value);
    for (const auto& [key, bytes] : options.attachments) ours[key] = tinygltf::Value(writer.view(bytes.data(), bytes.size(), 0));
    tinygltf::Value::Object extras;
    extras["spheremorph"] = tinygltf::Value(std::move(ours));
    model.asset.extras = tinygltf::Value(std::move(extras));
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.buffers[0].name = "";

  return writeGlbBytes(model, c.name);
}

std::vector<uint8_t> writeGlbBytes(tinygltf::Model& model, const std::string& what) {
  tinygltf::TinyGLTF gltf;
  std::ostringstream os;
  if (!gltf.WriteGltfSceneToStream(&model, os, false, true)) throw InputError("cannot write GLB for " + what);
  const std::string s = os.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

void saveGlbFile(const Character& c, const std::string& path, const SaveOptions& options) {
  writeFileBytes(saveGlb(c, options), path);
}

void writeFileBytes(const std::vector<uint8_t>& bytes, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError("cannot write " + path);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw InputError("cannot write " + path);
}

}  // namespace sm
