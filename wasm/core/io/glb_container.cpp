#include "io/glb_container.h"

#include <cstdio>
#include <cstring>

#include "common/error.h"

namespace sm {
namespace {

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

std::string hexPrefix(std::span<const uint8_t> bytes) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < bytes.size() && i < 4; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", bytes[i]);
    if (i) s += ' ';
    s += buf;
  }
  return s.empty() ? "nothing" : s;
}

}  // namespace

GltfContainer checkGltfContainer(std::span<const uint8_t> bytes, const std::string& name) {
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    if (bytes.size() < 20)
      throw InputError("truncated GLB: " + name + " has " + std::to_string(bytes.size()) +
                       " bytes, fewer than a GLB header and chunk header (20)");
    const uint32_t version = le32(bytes.data() + 4);
    const uint32_t length = le32(bytes.data() + 8);
    if (version != 2)
      throw InputError("unsupported GLB version " + std::to_string(version) + " in " + name +
                       " (only glTF 2.0 is supported)");
    if (length > bytes.size())
      throw InputError("truncated GLB: the header of " + name + " says " + std::to_string(length) +
                       " bytes, the file has " + std::to_string(bytes.size()));
    const uint32_t jsonLength = le32(bytes.data() + 12);
    const uint32_t jsonType = le32(bytes.data() + 16);
    if (jsonType != 0x4E4F534Au)
      throw InputError("broken GLB: the first chunk of " + name + " is not JSON");
    if (uint64_t(jsonLength) + 20 > length)
      throw InputError("truncated GLB: the JSON chunk of " + name + " (" +
                       std::to_string(jsonLength) + " bytes) runs past the end of the file");
    uint64_t offset = 20 + uint64_t(jsonLength);
    offset = (offset + 3) & ~uint64_t(3);
    if (offset + 8 <= length) {
      const uint32_t binLength = le32(bytes.data() + offset);
      if (offset + 8 + binLength > length)
        throw InputError("truncated GLB: the binary chunk of " + name + " (" +
                         std::to_string(binLength) + " bytes at offset " + std::to_string(offset) +
                         ") runs past the end of the file (" + std::to_string(length) + " bytes)");
    }
    return GltfContainer::Binary;
  }
  std::size_t i = 0;
  if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) i = 3;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r'))
    ++i;
  if (i < bytes.size() && bytes[i] == '{') return GltfContainer::Json;
  throw InputError("not glTF: " + name + " starts with " + hexPrefix(bytes) +
                   " (expected the GLB magic 'glTF' or a JSON object)");
}

}  // namespace sm
