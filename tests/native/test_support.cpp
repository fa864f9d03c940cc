#include "test_support.h"

#include "builtin/builtin.h"
#include "io/gltf_load.h"
#include "segment/segment.h"
#include "sphere/parameterize.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace smtest {

std::string charactersDir() {
  if (const char* env = std::getenv("SPHEREMORPH_CHARACTERS"); env && *env)
    return std::filesystem::is_directory(env) ? std::string(env) : std::string();
  const std::string dir = SM_CHARACTERS_DIR;
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

std::string corpusFile(const std::string& name) {
  const std::string dir = charactersDir();
  if (dir.empty()) return "";
  return dir + "/" + name;
}

std::optional<sm::Character> characterByStem(const std::string& stem) {
  for (const sm::BuiltinInfo& b : sm::builtinCharacters())
    if (b.id == stem) return b.make();
  const std::string path = corpusFile(stem + ".glb");
  if (path.empty()) return std::nullopt;
  return sm::loadGltfFile(path);
}

namespace {
PreparedPair preparePair(sm::Character a, sm::Character b, const nlohmann::json& pairsJson) {
  PreparedPair r;
  r.a = std::move(a);
  r.b = std::move(b);
  r.segA = sm::segmentCharacter(r.a);
  r.segB = sm::segmentCharacter(r.b);
  const sm::Pairing pairing = sm::pairingFromJson(pairsJson, r.a.skeleton, r.b.skeleton);
  r.major = sm::validateMajorPairs(pairing, r.a, r.segA, r.b, r.segB);
  r.pa = sm::parameterizeHierarchical(r.a, r.segA);
  r.pb = sm::parameterizeHierarchical(r.b, r.segB);
  return r;
}
}  // namespace

PreparedPair prepareBuiltinPair(const std::string& a, const std::string& b, const std::string& pairsJson) {
  return preparePair(sm::builtinCharacter(a).make(), sm::builtinCharacter(b).make(), nlohmann::json::parse(pairsJson));
}

std::optional<PreparedPair> prepareTestPair(const std::string& name) {
  const std::size_t dash = name.find('-');
  std::optional<sm::Character> a = characterByStem(name.substr(0, dash)), b = characterByStem(name.substr(dash + 1));
  if (!a || !b) return std::nullopt;
  std::ifstream in(std::string(SM_PAIRS_DIR) + "/" + name + ".json");
  if (!in) throw std::runtime_error("no pairing file tests/pairs/" + name + ".json");
  return preparePair(std::move(*a), std::move(*b), nlohmann::json::parse(in));
}

std::vector<uint8_t> bytesOf(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

namespace {

std::string base64(const std::vector<uint8_t>& data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    uint32_t v = data[i] << 16 | data[i + 1] << 8 | data[i + 2];
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i + 1 == data.size()) {
    uint32_t v = data[i] << 16;
    out += table[(v >> 18) & 63], out += table[(v >> 12) & 63], out += "==";
  } else if (i + 2 == data.size()) {
    uint32_t v = data[i] << 16 | data[i + 1] << 8;
    out += table[(v >> 18) & 63], out += table[(v >> 12) & 63], out += table[(v >> 6) & 63], out += "=";
  }
  return out;
}

template <typename T>
void append(std::vector<uint8_t>& buf, const std::vector<T>& values) {
  const auto* p = reinterpret_cast<const uint8_t*>(values.data());
  buf.insert(buf.end(), p, p + values.size() * sizeof(T));
}

}  // namespace

std::string tinyGltf(const TinyGltfOptions& o) {
  // Tetrahedron, outward-facing; joint 0 at the origin, joint 1 above it.
  std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (o.nanPosition) pos[4] = std::nanf("");
  std::vector<uint16_t> idx = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::vector<uint16_t> joints = {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  std::vector<float> weights = {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
  std::vector<float> times = {0, 0.5f, 1};
  std::vector<float> rot = {0, 0, 0, 1, 0, 0, 0.38268343f, 0.92387953f, 0, 0, 0, 1};
  std::vector<uint8_t> buf;
  append(buf, pos);      // 0: 48
  append(buf, idx);      // 48: 24
  append(buf, joints);   // 72: 32
  append(buf, weights);  // 104: 64
  append(buf, ibm);      // 168: 128
  append(buf, times);    // 296: 12
  append(buf, rot);      // 308: 48
  const int posCount = o.positionCountOverride >= 0 ? o.positionCountOverride : 4;
  std::string skinPart = o.skin ? R"(,"skin":0)" : "";
  std::string skins = o.skin ? R"("skins":[{"joints":[1,2],"inverseBindMatrices":4}],)" : "";
  std::string attrs = o.skin ? R"(,"JOINTS_0":2,"WEIGHTS_0":3)" : "";
  std::string animations = o.unnamedSplitAnimations
      ? R"("animations":[{"samplers":[{"input":5,"output":6}],"channels":[{"sampler":0,"target":{"node":1,"path":"rotation"}}]},
                         {"samplers":[{"input":5,"output":6}],"channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}]}],)"
      : R"("animations":[{"name":"Wave","samplers":[{"input":5,"output":6}],"channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}]}],)";
  return std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
"nodes":[{"name":"Body","mesh":0)") + skinPart + R"(},{"name":"Root","children":[2]},{"name":"Tip","translation":[0,1,0]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0)" + attrs + R"(},"indices":1}]}],)" + skins + animations +
R"("buffers":[{"byteLength":)" + std::to_string(buf.size()) +
R"(,"uri":"data:application/octet-stream;base64,)" + base64(buf) + R"("}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24},
{"buffer":0,"byteOffset":72,"byteLength":32},{"buffer":0,"byteOffset":104,"byteLength":64},
{"buffer":0,"byteOffset":168,"byteLength":128},{"buffer":0,"byteOffset":296,"byteLength":12},
{"buffer":0,"byteOffset":308,"byteLength":48}],
"accessors":[{"bufferView":0,"componentType":5126,"count":)" + std::to_string(posCount) +
R"(,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
{"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"},
{"bufferView":2,"componentType":5123,"count":4,"type":"VEC4"},
{"bufferView":3,"componentType":5126,"count":4,"type":"VEC4"},
{"bufferView":4,"componentType":5126,"count":2,"type":"MAT4"},
{"bufferView":5,"componentType":5126,"count":3,"type":"SCALAR","min":[0],"max":[1]},
{"bufferView":6,"componentType":5126,"count":3,"type":"VEC4"}]})";
}

}  // namespace smtest
