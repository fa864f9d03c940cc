#include "io/gltf_load.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <unordered_map>

#include "common/error.h"
#include "io/glb_container.h"
#include "io/gltf_accessors.h"
#include "io/tinygltf_config.h"
#include "mesh/weld.h"

namespace sm {
namespace {

// ---------------------------------------------------------------------------------------------
// Parsing

// Keeps every image's encoded bytes as they are: nothing is decoded at load time.
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

tinygltf::Model parseModel(std::span<const uint8_t> bytes, const std::string& name,
                           const std::string& baseDir) {
  const GltfContainer kind = checkGltfContainer(bytes, name);
  tinygltf::TinyGLTF parser;
  parser.SetImageLoader(keepEncodedImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok;
  if (kind == GltfContainer::Binary)
    ok = parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                     static_cast<unsigned int>(bytes.size()), baseDir);
  else
    ok = parser.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                    static_cast<unsigned int>(bytes.size()), baseDir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    std::replace(err.begin(), err.end(), '\n', ';');
    throw InputError("cannot parse glTF " + name + ": " + (err.empty() ? "unknown error" : err));
  }
  return model;
}

// ---------------------------------------------------------------------------------------------
// Node hierarchy

Transform nodeTransform(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[c * 4 + r];
    return Transform::fromMatrix(m);
  }
  Transform t;
  if (n.translation.size() == 3) t.translation = Vec3(n.translation[0], n.translation[1], n.translation[2]);
  if (n.rotation.size() == 4)
    t.rotation = Quat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized();
  if (n.scale.size() == 3) t.scale = Vec3(n.scale[0], n.scale[1], n.scale[2]);
  return t;
}

struct Hierarchy {
  std::vector<int> parent;  // per glTF node
  std::vector<Mat4> world;  // rest world matrices
};

Hierarchy buildHierarchy(const tinygltf::Model& model) {
  const int N = static_cast<int>(model.nodes.size());
  Hierarchy h;
  h.parent.assign(N, -1);
  for (int i = 0; i < N; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= N)
        throw InputError("node " + std::to_string(i) + " has child " + std::to_string(c) +
                         ", which does not exist");
      if (h.parent[c] >= 0)
        throw InputError("node " + std::to_string(c) + " has two parents (" +
                         std::to_string(h.parent[c]) + " and " + std::to_string(i) + ")");
      h.parent[c] = i;
    }
  h.world.assign(N, Mat4::Identity());
  std::vector<int> state(N, 0);  // 0 todo, 1 in progress, 2 done
  for (int i = 0; i < N; ++i) {
    std::vector<int> chain;
    for (int n = i; n >= 0 && state[n] != 2; n = h.parent[n]) {
      if (state[n] == 1)
        throw InputError("the node hierarchy has a cycle through node " + std::to_string(n));
      state[n] = 1;
      chain.push_back(n);
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      int n = *it;
      Mat4 local = nodeTransform(model.nodes[n]).matrix();
      h.world[n] = h.parent[n] >= 0 ? Mat4(h.world[h.parent[n]] * local) : local;
      state[n] = 2;
    }
  }
  return h;
}

std::string meshPlace(const tinygltf::Model& model, int meshIndex, int primitive) {
  const std::string& n = model.meshes[meshIndex].name;
  return "mesh " + std::to_string(meshIndex) + (n.empty() ? "" : " '" + n + "'") + " primitive " +
         std::to_string(primitive);
}

// ---------------------------------------------------------------------------------------------
// Primitives

struct PrimitiveData {
  std::vector<Vec3> positions;
  std::vector<Vec3f> normals;  // per stored vertex, may be empty
  std::vector<Vec2f> uvs;      // per stored vertex, may be empty
  std::vector<Vec4f> colors;   // per stored vertex (COLOR_0), may be empty
  std::vector<std::vector<std::pair<int, float>>> influences;  // character joint, weight
  std::vector<std::array<int, 3>> triangles;
  int material = -1;
};

std::vector<std::array<int, 3>> readTriangles(const tinygltf::Model& model,
                                              const tinygltf::Primitive& prim, std::size_t vertexCount,
                                              const std::string& place) {
  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    idx = readIndexAccessor(model, prim.indices, "indices of " + place);
    for (std::size_t i = 0; i < idx.size(); ++i)
      if (idx[i] >= vertexCount)
        throw InputError("accessor " + std::to_string(prim.indices) + " (indices of " + place +
                         "): index " + std::to_string(idx[i]) + " at position " + std::to_string(i) +
                         " is out of range (" + std::to_string(vertexCount) + " vertices)");
  } else {
    idx.resize(vertexCount);
    std::iota(idx.begin(), idx.end(), 0u);
  }
  std::vector<std::array<int, 3>> tris;
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (std::size_t i = 0; i + 2 < idx.size(); i += 3)
      tris.push_back({int(idx[i]), int(idx[i + 1]), int(idx[i + 2])});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < idx.size(); ++i)
      tris.push_back(i % 2 == 0 ? std::array<int, 3>{int(idx[i]), int(idx[i + 1]), int(idx[i + 2])}
                                : std::array<int, 3>{int(idx[i + 1]), int(idx[i]), int(idx[i + 2])});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (std::size_t i = 1; i + 1 < idx.size(); ++i)
      tris.push_back({int(idx[0]), int(idx[i]), int(idx[i + 1])});
  }
  return tris;
}

// UV transform of KHR_texture_transform on a material's base colour texture, baked into UVs.
struct UvTransform {
  bool active = false;
  double offset[2] = {0, 0}, rotation = 0, scale[2] = {1, 1};
  Vec2f apply(const Vec2f& uv) const {
    if (!active) return uv;
    double x = uv.x() * scale[0], y = uv.y() * scale[1];
    double c = std::cos(rotation), s = std::sin(rotation);
    return Vec2f(float(c * x + s * y + offset[0]), float(-s * x + c * y + offset[1]));
  }
};

UvTransform textureTransform(const tinygltf::Material& m, int* texCoord) {
  UvTransform t;
  *texCoord = 0;
  const auto& info = m.pbrMetallicRoughness.baseColorTexture;
  if (info.index < 0) return t;
  *texCoord = info.texCoord;
  auto it = info.extensions.find("KHR_texture_transform");
  if (it == info.extensions.end() || !it->second.IsObject()) return t;
  const tinygltf::Value& v = it->second;
  t.active = true;
  auto number = [](const tinygltf::Value& x) { return x.IsNumber() ? x.GetNumberAsDouble() : 0.0; };
  if (v.Has("offset") && v.Get("offset").ArrayLen() == 2)
    t.offset[0] = number(v.Get("offset").Get(0)), t.offset[1] = number(v.Get("offset").Get(1));
  if (v.Has("scale") && v.Get("scale").ArrayLen() == 2)
    t.scale[0] = number(v.Get("scale").Get(0)), t.scale[1] = number(v.Get("scale").Get(1));
  if (v.Has("rotation")) t.rotation = number(v.Get("rotation"));
  if (v.Has("texCoord") && v.Get("texCoord").IsInt()) *texCoord = v.Get("texCoord").GetNumberAsInt();
  return t;
}

// ---------------------------------------------------------------------------------------------
// The loader

class Loader {
 public:
  Loader(const tinygltf::Model& model, const std::string& name, const LoadOptions& options,
         const ProgressFn& progress)
      : model_(model), name_(name), options_(options), progress_(progress) {}

  Character run() {
    character_.name = name_;
    hierarchy_ = buildHierarchy(model_);
    collectJoints();
    report(progress_, "load", 0.2);
    collectPrimitives();
    report(progress_, "load", 0.5);
    keepNodes();
    weldMesh();
    report(progress_, "load", 0.8);
    readMaterials();
    readAnimations();
    report(progress_, "load", 1.0);
    return std::move(character_);
  }

 private:
  // Joints: the union of all skins' joints, in order of first appearance.
  void collectJoints() {
    if (model_.skins.empty())
      throw InputError("no skin: " + name_ +
                       " has no skins (a character must be a skinned, rigged mesh)");
    character_.report.skins = static_cast<int>(model_.skins.size());
    skinJoint_.resize(model_.skins.size());
    skinBindCorrection_.resize(model_.skins.size());
    for (std::size_t s = 0; s < model_.skins.size(); ++s) {
      const tinygltf::Skin& skin = model_.skins[s];
      const std::string place = "skin " + std::to_string(s);
      if (skin.joints.empty()) throw InputError(place + " has no joints");
      std::vector<float> ibm;
      if (skin.inverseBindMatrices >= 0) {
        ibm = readFloatAccessor(model_, skin.inverseBindMatrices,
                                "inverseBindMatrices of " + place, TINYGLTF_TYPE_MAT4);
        if (ibm.size() < 16 * skin.joints.size())
          throw InputError(place + ": " + std::to_string(ibm.size() / 16) +
                           " inverse bind matrices for " + std::to_string(skin.joints.size()) +
                           " joints");
      }
      for (std::size_t k = 0; k < skin.joints.size(); ++k) {
        const int node = skin.joints[k];
        if (node < 0 || node >= static_cast<int>(model_.nodes.size()))
          throw InputError(place + ": joint " + std::to_string(k) + " is node " +
                           std::to_string(node) + ", which does not exist");
        Mat4 inverseBind = Mat4::Identity();
        if (!ibm.empty())
          for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) inverseBind(r, c) = ibm[16 * k + c * 4 + r];
        auto [it, added] = jointOfNode_.emplace(node, static_cast<int>(jointNodes_.size()));
        if (added) {
          if (jointNodes_.size() >= options_.maxJoints)
            throw InputError("absurd size: more than " + std::to_string(options_.maxJoints) +
                             " joints in " + name_);
          jointNodes_.push_back(node);
          inverseBind_.push_back(inverseBind);
          skinBindCorrection_[s].push_back(Mat4::Identity());
        } else {
          // The same joint in another skin: re-express this skin's bind space in the first one's.
          const Mat4 dress = inverseBind_[it->second].inverse();
          skinBindCorrection_[s].push_back(dress * inverseBind);
        }
        skinJoint_[s].push_back(it->second);
      }
    }
  }

  // Reads every mesh node: skinned primitives go into the character's mesh, unskinned mesh
  // nodes become accessories.
  void collectPrimitives() {
    std::size_t triangleTotal = 0;
    for (int n = 0; n < static_cast<int>(model_.nodes.size()); ++n) {
      const tinygltf::Node& node = model_.nodes[n];
      if (node.mesh < 0) continue;
      if (node.mesh >= static_cast<int>(model_.meshes.size()))
        throw InputError("node " + std::to_string(n) + " refers to mesh " +
                         std::to_string(node.mesh) + ", which does not exist");
      if (node.skin >= static_cast<int>(model_.skins.size()))
        throw InputError("node " + std::to_string(n) + " refers to skin " +
                         std::to_string(node.skin) + ", which does not exist");
      const tinygltf::Mesh& mesh = model_.meshes[node.mesh];
      bool hasTargets = false;
      std::vector<PrimitiveData> rigid;
      for (int p = 0; p < static_cast<int>(mesh.primitives.size()); ++p) {
        const tinygltf::Primitive& prim = mesh.primitives[p];
        hasTargets |= !prim.targets.empty();
        const std::string place = meshPlace(model_, node.mesh, p) + " on node " + std::to_string(n);
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
          character_.report.warnings.push_back(place + ": not triangles (mode " +
                                               std::to_string(mode) + "), skipped");
          continue;
        }
        const bool skinned = node.skin >= 0 && prim.attributes.count("JOINTS_0") &&
                             prim.attributes.count("WEIGHTS_0");
        if (node.skin >= 0 && !skinned)
          character_.report.warnings.push_back(place +
                                               ": skinned node without JOINTS_0/WEIGHTS_0, kept rigid");
        // Skinned positions stay as stored: glTF skins them as sum w * jointWorld * IBM * v,
        // ignoring the mesh node's transform (so do three.js and the validator's viewers).
        PrimitiveData data = readPrimitive(prim, place, skinned ? node.skin : -1, Mat4::Identity());
        triangleTotal += data.triangles.size();
        if (triangleTotal > options_.maxTriangles)
          throw InputError("absurd size: more than " + std::to_string(options_.maxTriangles) +
                           " triangles in " + name_);
        if (skinned) {
          character_.report.sourceVertices += static_cast<int>(data.positions.size());
          character_.report.sourceTriangles += static_cast<int>(data.triangles.size());
          ++character_.report.primitives;
          skinned_.push_back(std::move(data));
        } else {
          rigid.push_back(std::move(data));
        }
      }
      if (hasTargets)
        character_.report.warnings.push_back("mesh " + std::to_string(node.mesh) +
                                             ": morph targets are not kept");
      if (!rigid.empty()) rigidNodes_.push_back({n, std::move(rigid)});
    }
    if (skinned_.empty())
      throw InputError("no skin: no mesh of " + name_ + " is skinned (JOINTS_0 and WEIGHTS_0 on a node with a skin)");
  }

  PrimitiveData readPrimitive(const tinygltf::Primitive& prim, const std::string& place, int skin,
                              const Mat4& meshWorld) {
    PrimitiveData d;
    auto attr = [&](const char* key) {
      auto it = prim.attributes.find(key);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    const int posIndex = attr("POSITION");
    if (posIndex < 0) throw InputError(place + " has no POSITION");
    std::vector<float> pos =
        readFloatAccessor(model_, posIndex, "POSITION of " + place, TINYGLTF_TYPE_VEC3);
    const std::size_t V = pos.size() / 3;
    const Mat3 normalMatrix = meshWorld.topLeftCorner<3, 3>().inverse().transpose();
    d.positions.resize(V);
    for (std::size_t i = 0; i < V; ++i)
      d.positions[i] = transformPoint(meshWorld, Vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]));
    if (int ni = attr("NORMAL"); ni >= 0) {
      std::vector<float> nor = readFloatAccessor(model_, ni, "NORMAL of " + place, TINYGLTF_TYPE_VEC3);
      if (nor.size() != pos.size())
        throw InputError(place + ": NORMAL has " + std::to_string(nor.size() / 3) +
                         " elements, POSITION " + std::to_string(V));
      d.normals.resize(V);
      for (std::size_t i = 0; i < V; ++i) {
        Vec3 n = normalMatrix * Vec3(nor[3 * i], nor[3 * i + 1], nor[3 * i + 2]);
        d.normals[i] = (n.norm() > 0 ? n.normalized() : n).cast<float>();
      }
    }
    d.material = prim.material;
    if (d.material >= static_cast<int>(model_.materials.size()))
      throw InputError(place + " refers to material " + std::to_string(d.material) +
                       ", which does not exist");
    int texCoord = 0;
    UvTransform uvTransform;
    if (d.material >= 0) uvTransform = textureTransform(model_.materials[d.material], &texCoord);
    const std::string uvKey = "TEXCOORD_" + std::to_string(texCoord);
    if (int ti = attr(uvKey.c_str()); ti >= 0) {
      std::vector<float> uv = readFloatAccessor(model_, ti, uvKey + " of " + place, TINYGLTF_TYPE_VEC2);
      if (uv.size() / 2 != V)
        throw InputError(place + ": " + uvKey + " has " + std::to_string(uv.size() / 2) +
                         " elements, POSITION " + std::to_string(V));
      d.uvs.resize(V);
      for (std::size_t i = 0; i < V; ++i) d.uvs[i] = uvTransform.apply(Vec2f(uv[2 * i], uv[2 * i + 1]));
    }
    if (int ci = attr("COLOR_0"); ci >= 0) {
      int components = 0;
      std::vector<float> col = readFloatAccessor(model_, ci, "COLOR_0 of " + place, -1, &components);
      if ((components != 3 && components != 4) || col.size() / components != V)
        throw InputError(place + ": COLOR_0 must be one VEC3 or VEC4 per vertex");
      d.colors.resize(V);
      for (std::size_t i = 0; i < V; ++i)
        d.colors[i] = Vec4f(col[components * i], col[components * i + 1], col[components * i + 2],
                            components == 4 ? col[components * i + 3] : 1.0f);
    }
    if (skin >= 0) readInfluences(prim, place, skin, &d);
    d.triangles = readTriangles(model_, prim, V, place);
    return d;
  }

  void readInfluences(const tinygltf::Primitive& prim, const std::string& place, int skin,
                      PrimitiveData* d) {
    const std::size_t V = d->positions.size();
    d->influences.assign(V, {});
    const std::vector<int>& joints = skinJoint_[skin];
    for (int set = 0;; ++set) {
      auto ji = prim.attributes.find("JOINTS_" + std::to_string(set));
      auto wi = prim.attributes.find("WEIGHTS_" + std::to_string(set));
      if (ji == prim.attributes.end() || wi == prim.attributes.end()) break;
      const std::string js = "JOINTS_" + std::to_string(set) + " of " + place;
      const std::string ws = "WEIGHTS_" + std::to_string(set) + " of " + place;
      std::vector<uint32_t> j = readIndexAccessor(model_, ji->second, js);
      std::vector<float> w = readFloatAccessor(model_, wi->second, ws, TINYGLTF_TYPE_VEC4);
      if (j.size() != 4 * V || w.size() != 4 * V)
        throw InputError(place + ": JOINTS_" + std::to_string(set) + "/WEIGHTS_" +
                         std::to_string(set) + " do not have one VEC4 per vertex");
      for (std::size_t v = 0; v < V; ++v)
        for (int k = 0; k < 4; ++k) {
          const float weight = w[4 * v + k];
          if (weight < 0)
            throw InputError(ws + ": vertex " + std::to_string(v) + " has a negative weight");
          if (weight == 0) continue;
          if (j[4 * v + k] >= joints.size())
            throw InputError(js + ": vertex " + std::to_string(v) + " uses joint " +
                             std::to_string(j[4 * v + k]) + " but skin " + std::to_string(skin) +
                             " has " + std::to_string(joints.size()));
          d->influences[v].emplace_back(joints[j[4 * v + k]], weight);
        }
    }
    // Re-express positions of a skin whose bind space differs from the character's.
    const std::vector<Mat4>& correction = skinBindCorrection_[skin];
    bool identity = true;
    for (const Mat4& m : correction) identity &= m.isIdentity(1e-6);
    if (identity) return;
    std::vector<int> skinIndexOf(jointNodes_.size(), -1);
    for (std::size_t k = 0; k < joints.size(); ++k) skinIndexOf[joints[k]] = static_cast<int>(k);
    for (std::size_t v = 0; v < V; ++v) {
      Mat4 blend = Mat4::Zero();
      float total = 0;
      for (auto [joint, weight] : d->influences[v]) {
        blend += weight * correction[skinIndexOf[joint]];
        total += weight;
      }
      if (total > 0) d->positions[v] = transformPoint(blend / total, d->positions[v]);
    }
  }

  // Kept nodes: joints, their ancestors, accessory nodes and their ancestors; source order.
  void keepNodes() {
    const int N = static_cast<int>(model_.nodes.size());
    std::vector<uint8_t> keep(N, 0);
    auto keepChain = [&](int n) {
      for (; n >= 0 && !keep[n]; n = hierarchy_.parent[n]) keep[n] = 1;
    };
    for (int node : jointNodes_) keepChain(node);
    for (const auto& r : rigidNodes_) keepChain(r.node);
    nodeIndex_.assign(N, -1);
    Skeleton& sk = character_.skeleton;
    for (int n = 0; n < N; ++n)
      if (keep[n]) {
        nodeIndex_[n] = static_cast<int>(sk.nodes.size());
        sk.nodes.push_back({model_.nodes[n].name, -1, nodeTransform(model_.nodes[n]), n});
      }
    for (Node& node : sk.nodes)
      if (hierarchy_.parent[node.sourceIndex] >= 0)
        node.parent = nodeIndex_[hierarchy_.parent[node.sourceIndex]];
    for (std::size_t j = 0; j < jointNodes_.size(); ++j) {
      Joint joint;
      joint.node = nodeIndex_[jointNodes_[j]];
      joint.inverseBind = inverseBind_[j];
      joint.dressPose = inverseBind_[j].inverse();
      for (int p = hierarchy_.parent[jointNodes_[j]]; p >= 0; p = hierarchy_.parent[p]) {
        auto it = jointOfNode_.find(p);
        if (it != jointOfNode_.end()) {
          joint.parent = it->second;
          break;
        }
      }
      sk.joints.push_back(joint);
    }
    for (auto& r : rigidNodes_) {
      Accessory acc;
      acc.node = nodeIndex_[r.node];
      const tinygltf::Node& src = model_.nodes[r.node];
      acc.name = !src.name.empty() ? src.name : model_.meshes[src.mesh].name;
      for (int p = r.node; p >= 0; p = hierarchy_.parent[p]) {
        auto it = jointOfNode_.find(p);
        if (it != jointOfNode_.end()) {
          acc.joint = it->second;
          break;
        }
      }
      acc.mesh = assemble(r.primitives, nullptr);
      character_.accessories.push_back(std::move(acc));
    }
  }

  // Welds primitives into one mesh with corner attributes. With `skin`, also merges weights.
  Mesh assemble(std::vector<PrimitiveData>& prims, SkinWeights* skin) {
    std::vector<Vec3> all;
    for (const auto& p : prims) all.insert(all.end(), p.positions.begin(), p.positions.end());
    int unique = 0;
    const double diag = boundingBoxDiagonal(all);
    std::vector<int> weld = weldPoints(all, options_.weldTolerance * diag, &unique);
    Mesh mesh;
    mesh.positions.assign(unique, Vec3::Zero());
    std::vector<int> copies(unique, 0);
    for (std::size_t i = 0; i < all.size(); ++i)
      if (copies[weld[i]]++ == 0) mesh.positions[weld[i]] = all[i];
    if (skin) character_.report.seamVerticesMerged = static_cast<int>(all.size()) - unique;

    const bool anyNormals = std::any_of(prims.begin(), prims.end(), [](auto& p) { return !p.normals.empty(); });
    const bool anyUVs = std::any_of(prims.begin(), prims.end(), [](auto& p) { return !p.uvs.empty(); });
    const bool anyColors = std::any_of(prims.begin(), prims.end(), [](auto& p) { return !p.colors.empty(); });
    std::set<std::array<int, 3>> seen;
    std::size_t base = 0;
    int degenerate = 0, duplicate = 0;
    for (const auto& p : prims) {
      const int material = materialSlot(p.material);
      for (const auto& t : p.triangles) {
        std::array<int, 3> w{weld[base + t[0]], weld[base + t[1]], weld[base + t[2]]};
        if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
          ++degenerate;
          continue;
        }
        std::array<int, 3> key = w;
        std::sort(key.begin(), key.end());
        if (!seen.insert(key).second) ++duplicate;
        mesh.triangles.push_back(w);
        mesh.triangleMaterial.push_back(material);
        const Vec3 faceNormal =
            (all[base + t[1]] - all[base + t[0]]).cross(all[base + t[2]] - all[base + t[0]]).normalized();
        for (int k = 0; k < 3; ++k) {
          if (anyNormals)
            mesh.cornerNormals.push_back(p.normals.empty() ? faceNormal.cast<float>() : p.normals[t[k]]);
          if (anyUVs) mesh.cornerUVs.push_back(p.uvs.empty() ? Vec2f::Zero() : p.uvs[t[k]]);
          if (anyColors) mesh.cornerColors.push_back(p.colors.empty() ? Vec4f::Ones() : p.colors[t[k]]);
        }
      }
      base += p.positions.size();
    }
    if (skin) {
      character_.report.degenerateTrianglesDropped = degenerate;
      character_.report.duplicateTriangles = duplicate;
      mergeWeights(prims, weld, unique, skin);
    } else {
      character_.report.accessoryTrianglesDropped += degenerate;
    }
    return mesh;
  }

  void mergeWeights(const std::vector<PrimitiveData>& prims, const std::vector<int>& weld, int unique,
                    SkinWeights* skin) {
    const int J = static_cast<int>(jointNodes_.size());
    std::vector<std::vector<std::map<int, double>>> copyWeights(unique);
    std::vector<std::map<int, double>> sum(unique);
    std::vector<double> conflict(unique, 0);
    std::size_t i = 0;
    auto normalized = [](std::vector<std::pair<int, float>> w) {
      double total = 0;
      for (auto& e : w) total += e.second;
      std::map<int, double> m;
      for (auto& e : w) m[e.first] += total > 0 ? e.second / total : 0;
      return m;
    };
    for (const auto& p : prims)
      for (std::size_t v = 0; v < p.positions.size(); ++v, ++i) {
        const int u = weld[i];
        std::map<int, double> w = normalized(p.influences[v]);
        for (const auto& other : copyWeights[u]) {
          double l1 = 0;
          for (auto& [j, x] : w) l1 += std::abs(x - (other.count(j) ? other.at(j) : 0.0));
          for (auto& [j, x] : other)
            if (!w.count(j)) l1 += x;
          if (l1 > 1e-5) ++character_.report.weightConflictPairs;
          conflict[u] = std::max(conflict[u], l1);
        }
        for (auto& [j, x] : w) sum[u][j] += x;
        copyWeights[u].push_back(std::move(w));
      }
    int unweighted = 0;
    const int fallback = mainRootJoint();
    skin->offsets.assign(1, 0);
    skin->joints.clear();
    skin->weights.clear();
    std::vector<std::pair<float, int>> row;
    for (int u = 0; u < unique; ++u) {
      if (conflict[u] > 1e-5) {
        ++character_.report.weightConflicts;
        character_.report.maxWeightConflict = std::max(character_.report.maxWeightConflict, conflict[u]);
      }
      row.clear();
      double total = 0;
      for (auto& [j, x] : sum[u])
        if (x > 0) total += x;
      for (auto& [j, x] : sum[u])
        if (x > 0) row.emplace_back(static_cast<float>(x / total), j);
      if (row.empty()) {
        ++unweighted;
        row.emplace_back(1.0f, fallback);
      }
      std::sort(row.begin(), row.end(), [](auto& a, auto& b) {
        return a.first != b.first ? a.first > b.first : a.second < b.second;
      });
      for (auto& [x, j] : row) {
        SM_ASSERT(j >= 0 && j < J, "joint index");
        skin->joints.push_back(j);
        skin->weights.push_back(x);
      }
      skin->offsets.push_back(static_cast<int>(skin->joints.size()));
    }
    if (unweighted)
      character_.report.warnings.push_back(std::to_string(unweighted) +
                                           " vertices had no weight; bound to the root joint");
  }

  int mainRootJoint() const {
    // Before keepNodes the joint parents are not set; use the node hierarchy directly.
    int best = 0, bestSize = -1;
    for (std::size_t j = 0; j < jointNodes_.size(); ++j) {
      bool root = true;
      for (int p = hierarchy_.parent[jointNodes_[j]]; p >= 0 && root; p = hierarchy_.parent[p])
        root = !jointOfNode_.count(p);
      if (!root) continue;
      int size = 0;
      for (int k : jointNodes_)
        for (int p = k; p >= 0; p = hierarchy_.parent[p])
          if (p == jointNodes_[j]) ++size;
      if (size > bestSize) best = static_cast<int>(j), bestSize = size;
    }
    return best;
  }

  void weldMesh() {
    character_.mesh = assemble(skinned_, &character_.skin);
    if (character_.mesh.triangles.empty())
      throw InputError("no triangles: the skinned mesh of " + name_ + " has no valid triangle");
  }

  // Material slots: glTF material index -> Character material; -1 -> a default material.
  int materialSlot(int gltfMaterial) {
    auto it = materialSlot_.find(gltfMaterial);
    if (it != materialSlot_.end()) return it->second;
    int slot = static_cast<int>(materialSource_.size());
    materialSource_.push_back(gltfMaterial);
    materialSlot_[gltfMaterial] = slot;
    return slot;
  }

  void readMaterials() {
    std::map<int, int> textureSlot;
    std::map<int, int> imageSlot;
    for (int source : materialSource_) {
      Material m;
      if (source < 0) {
        m.name = "default";
        character_.materials.push_back(m);
        continue;
      }
      const tinygltf::Material& g = model_.materials[source];
      m.name = g.name;
      const auto& pbr = g.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() == 4)
        m.baseColorFactor = Vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                 pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
      m.metallicFactor = pbr.metallicFactor;
      m.roughnessFactor = pbr.roughnessFactor;
      if (g.emissiveFactor.size() == 3)
        m.emissiveFactor = Vec3(g.emissiveFactor[0], g.emissiveFactor[1], g.emissiveFactor[2]);
      m.alphaMode = g.alphaMode.empty() ? "OPAQUE" : g.alphaMode;
      m.alphaCutoff = g.alphaCutoff;
      m.doubleSided = g.doubleSided;
      m.unlit = g.extensions.count("KHR_materials_unlit") > 0;
      const int tex = pbr.baseColorTexture.index;
      if (tex >= 0) m.baseColorTexture = textureIndex(tex, textureSlot, imageSlot);
      character_.materials.push_back(m);
    }
  }

  int textureIndex(int tex, std::map<int, int>& textureSlot, std::map<int, int>& imageSlot) {
    if (auto it = textureSlot.find(tex); it != textureSlot.end()) return it->second;
    if (tex >= static_cast<int>(model_.textures.size()))
      throw InputError("texture " + std::to_string(tex) + " does not exist");
    const tinygltf::Texture& t = model_.textures[tex];
    if (t.source < 0 || t.source >= static_cast<int>(model_.images.size())) {
      character_.report.warnings.push_back("texture " + std::to_string(tex) + " has no image; dropped");
      return textureSlot[tex] = -1;
    }
    int image;
    if (auto it = imageSlot.find(t.source); it != imageSlot.end()) {
      image = it->second;
    } else {
      const tinygltf::Image& g = model_.images[t.source];
      Image img;
      img.name = g.name;
      img.bytes = g.image;
      img.mimeType = g.mimeType;
      if (img.bytes.size() >= 4 && img.bytes[0] == 0x89 && img.bytes[1] == 'P') img.mimeType = "image/png";
      else if (img.bytes.size() >= 2 && img.bytes[0] == 0xFF && img.bytes[1] == 0xD8) img.mimeType = "image/jpeg";
      if (img.bytes.empty() || (img.mimeType != "image/png" && img.mimeType != "image/jpeg")) {
        character_.report.warnings.push_back("image " + std::to_string(t.source) +
                                             " is missing or not PNG/JPEG; texture dropped");
        return textureSlot[tex] = -1;
      }
      image = imageSlot[t.source] = static_cast<int>(character_.images.size());
      character_.images.push_back(std::move(img));
    }
    Texture out;
    out.image = image;
    if (t.sampler >= 0 && t.sampler < static_cast<int>(model_.samplers.size())) {
      const tinygltf::Sampler& s = model_.samplers[t.sampler];
      out.magFilter = s.magFilter;
      out.minFilter = s.minFilter;
      out.wrapS = s.wrapS;
      out.wrapT = s.wrapT;
    }
    int slot = static_cast<int>(character_.textures.size());
    character_.textures.push_back(out);
    return textureSlot[tex] = slot;
  }

  // Animations. Consecutive unnamed animations on disjoint nodes are one motion split per node
  // (COLLADA2GLTF's habit, cesium_man.glb): they are grouped into one clip.
  void readAnimations() {
    for (int a = 0; a < static_cast<int>(model_.animations.size()); ++a) {
      const tinygltf::Animation& anim = model_.animations[a];
      std::vector<Channel> channels;
      std::set<int> nodes;
      for (int c = 0; c < static_cast<int>(anim.channels.size()); ++c)
        if (auto ch = readChannel(anim, a, c)) {
          nodes.insert(ch->node);
          channels.push_back(std::move(*ch));
        }
      if (channels.empty()) {
        character_.report.warnings.push_back("animation " + std::to_string(a) +
                                             " animates nothing the character keeps; dropped");
        continue;
      }
      const bool joinPrevious = anim.name.empty() && !character_.clips.empty() &&
                                lastClipUnnamed_ && disjoint(lastClipNodes_, nodes);
      if (!joinPrevious) {
        Clip clip;
        clip.name = anim.name.empty() ? "#" + std::to_string(a) : anim.name;
        character_.clips.push_back(std::move(clip));
        lastClipNodes_.clear();
        lastClipUnnamed_ = anim.name.empty();
      } else {
        ++character_.report.animationsGrouped;
      }
      Clip& clip = character_.clips.back();
      clip.sourceAnimations.push_back(a);
      for (Channel& ch : channels) {
        if (!ch.times.empty()) clip.duration = std::max(clip.duration, double(ch.times.back()));
        clip.channels.push_back(std::move(ch));
      }
      lastClipNodes_.insert(nodes.begin(), nodes.end());
    }
  }

  static bool disjoint(const std::set<int>& a, const std::set<int>& b) {
    for (int x : b)
      if (a.count(x)) return false;
    return true;
  }

  std::optional<Channel> readChannel(const tinygltf::Animation& anim, int a, int c) {
    const tinygltf::AnimationChannel& ch = anim.channels[c];
    const std::string place = "animation " + std::to_string(a) + " channel " + std::to_string(c);
    Channel out;
    if (ch.target_path == "translation") out.path = ChannelPath::Translation;
    else if (ch.target_path == "rotation") out.path = ChannelPath::Rotation;
    else if (ch.target_path == "scale") out.path = ChannelPath::Scale;
    else return std::nullopt;  // morph weights and extensions are not kept
    if (ch.target_node < 0 || ch.target_node >= static_cast<int>(model_.nodes.size()))
      throw InputError(place + ": target node " + std::to_string(ch.target_node) + " does not exist");
    out.node = nodeIndex_[ch.target_node];
    if (out.node < 0) return std::nullopt;  // a node the character does not keep
    if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
      throw InputError(place + ": sampler " + std::to_string(ch.sampler) + " does not exist");
    const tinygltf::AnimationSampler& s = anim.samplers[ch.sampler];
    if (s.interpolation == "STEP") out.interpolation = Interpolation::Step;
    else if (s.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::CubicSpline;
    else out.interpolation = Interpolation::Linear;
    out.times = readFloatAccessor(model_, s.input, "input of " + place, TINYGLTF_TYPE_SCALAR);
    for (std::size_t i = 1; i < out.times.size(); ++i)
      if (out.times[i] < out.times[i - 1])
        throw InputError("input of " + place + ": key times decrease at key " + std::to_string(i));
    int components = 0;
    out.values = readFloatAccessor(model_, s.output, "output of " + place, -1, &components);
    if (components != out.components())
      throw InputError("output of " + place + ": " + std::to_string(components) +
                       " components for a " + ch.target_path + " channel");
    const std::size_t perKey = out.interpolation == Interpolation::CubicSpline ? 3 : 1;
    if (out.values.size() != out.times.size() * perKey * components)
      throw InputError(place + ": " + std::to_string(out.times.size()) + " key times but " +
                       std::to_string(out.values.size() / components) + " values");
    if (out.times.empty()) return std::nullopt;
    return out;
  }

  const tinygltf::Model& model_;
  const std::string& name_;
  const LoadOptions& options_;
  const ProgressFn& progress_;
  Character character_;
  Hierarchy hierarchy_;
  std::vector<int> jointNodes_;                 // character joint -> glTF node
  std::vector<Mat4> inverseBind_;               // character joint -> inverse bind matrix
  std::unordered_map<int, int> jointOfNode_;    // glTF node -> character joint
  std::vector<std::vector<int>> skinJoint_;     // skin, skin joint -> character joint
  std::vector<std::vector<Mat4>> skinBindCorrection_;
  std::vector<PrimitiveData> skinned_;
  struct RigidNode { int node; std::vector<PrimitiveData> primitives; };
  std::vector<RigidNode> rigidNodes_;
  std::vector<int> nodeIndex_;                  // glTF node -> kept node, -1 if dropped
  std::map<int, int> materialSlot_;
  std::vector<int> materialSource_;
  std::set<int> lastClipNodes_;
  bool lastClipUnnamed_ = false;
};

}  // namespace

Character loadGltf(std::span<const uint8_t> bytes, const std::string& name,
                   const LoadOptions& options, const ProgressFn& progress) {
  if (bytes.size() > options.maxBytes)
    throw InputError("absurd size: " + name + " has " + std::to_string(bytes.size()) +
                     " bytes (the limit is " + std::to_string(options.maxBytes) + ")");
  report(progress, "parse", 0.0);
  tinygltf::Model model = parseModel(bytes, name, "");
  report(progress, "parse", 1.0);
  return Loader(model, name, options, progress).run();
}

std::vector<uint8_t> readFileBytes(const std::string& path, std::size_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + path);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError("cannot read " + path);
  if (static_cast<std::size_t>(size) > maxBytes)
    throw InputError("absurd size: " + path + " has " + std::to_string(size) + " bytes");
  std::vector<uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) throw InputError("cannot read " + path);
  return bytes;
}

Character loadGltfFile(const std::string& path, const LoadOptions& options,
                       const ProgressFn& progress) {
  const std::vector<uint8_t> bytes = readFileBytes(path, options.maxBytes);
  std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  return loadGltf(bytes, name, options, progress);
}

}  // namespace sm
