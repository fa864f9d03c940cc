// Writing typed arrays into a tinygltf model's one binary buffer (bufferViews + accessors).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "io/tinygltf_config.h"

namespace sm {

// Appends typed data to the one binary buffer and makes bufferViews and accessors for it.
class GltfBufferWriter {
 public:
  explicit GltfBufferWriter(tinygltf::Model& model) : model_(model) {
    model_.buffers.emplace_back();
  }

  int view(const void* data, std::size_t bytes, int target) {
    auto& buf = model_.buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    if (target) v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    model_.bufferViews.push_back(v);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  template <typename T>
  int accessor(const std::vector<T>& values, int componentType, int type, int components,
               int target, bool minMax, bool normalized = false) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(T), target);
    a.componentType = componentType;
    a.type = type;
    a.count = values.size() / components;
    a.normalized = normalized;
    if (minMax && a.count > 0) {
      a.minValues.assign(components, 0);
      a.maxValues.assign(components, 0);
      for (int c = 0; c < components; ++c) {
        double lo = values[c], hi = values[c];
        for (std::size_t i = 0; i < a.count; ++i) {
          lo = std::min(lo, double(values[i * components + c]));
          hi = std::max(hi, double(values[i * components + c]));
        }
        a.minValues[c] = lo;
        a.maxValues[c] = hi;
      }
    }
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

 private:
  tinygltf::Model& model_;
};

/// Serializes `model` as GLB bytes; throws InputError naming `what` on failure.
std::vector<uint8_t> writeGlbBytes(tinygltf::Model& model, const std::string& what);

}  // namespace sm
