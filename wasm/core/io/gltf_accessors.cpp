#include "io/gltf_accessors.h"

#include <cmath>
#include <cstring>

#include "common/error.h"

namespace sm {
namespace {

std::string accessorPlace(int index, const std::string& what) {
  return "accessor " + std::to_string(index) + " (" + what + ")";
}

int componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
    default: return 0;
  }
}

double readComponent(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v; std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v; std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v; std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v; std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); return v; }
    default: return 0;
  }
}

// Validated view of a strided block of elements inside a buffer.
struct ElementBlock {
  const unsigned char* data = nullptr;
  std::size_t stride = 0, count = 0;
  int componentType = 0, components = 0;
};

ElementBlock locate(const tinygltf::Model& model, int bufferViewIndex, std::size_t byteOffset,
                    std::size_t count, int componentType, int components, const std::string& place) {
  ElementBlock block;
  block.count = count;
  block.componentType = componentType;
  block.components = components;
  const int csize = componentSize(componentType);
  if (csize == 0)
    throw InputError(place + ": unknown componentType " + std::to_string(componentType));
  const std::size_t elementSize = static_cast<std::size_t>(csize) * components;
  if (bufferViewIndex < 0 || bufferViewIndex >= static_cast<int>(model.bufferViews.size()))
    throw InputError(place + ": bufferView " + std::to_string(bufferViewIndex) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[bufferViewIndex];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    throw InputError(place + ": bufferView " + std::to_string(bufferViewIndex) +
                     " refers to missing buffer " + std::to_string(view.buffer));
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
    throw InputError(place + ": bufferView " + std::to_string(bufferViewIndex) + " (offset " +
                     std::to_string(view.byteOffset) + ", length " + std::to_string(view.byteLength) +
                     ") runs past the end of buffer " + std::to_string(view.buffer) + " (" +
                     std::to_string(buffer.data.size()) + " bytes)");
  block.stride = view.byteStride ? view.byteStride : elementSize;
  if (block.stride < elementSize)
    throw InputError(place + ": byteStride " + std::to_string(view.byteStride) +
                     " is smaller than the element size " + std::to_string(elementSize));
  if (count > 0) {
    // Overflow-safe form of: byteOffset + stride*(count-1) + elementSize <= byteLength.
    const std::size_t limit = view.byteLength;
    if (byteOffset > limit || elementSize > limit - byteOffset ||
        (count - 1) > (limit - byteOffset - elementSize) / block.stride)
      throw InputError(place + ": " + std::to_string(count) + " elements at offset " +
                       std::to_string(byteOffset) + " run past the end of bufferView " +
                       std::to_string(bufferViewIndex) + " (" + std::to_string(limit) + " bytes)");
  }
  block.data = buffer.data.data() + view.byteOffset + byteOffset;
  return block;
}

const tinygltf::Accessor& checkedAccessor(const tinygltf::Model& model, int index,
                                          const std::string& what) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    throw InputError(accessorPlace(index, what) + ": accessor does not exist (the file has " +
                     std::to_string(model.accessors.size()) + ")");
  return model.accessors[index];
}

template <typename T, typename Convert>
std::vector<T> readAccessor(const tinygltf::Model& model, int index, const std::string& what,
                            int* componentsOut, Convert convert) {
  const tinygltf::Accessor& acc = checkedAccessor(model, index, what);
  const std::string place = accessorPlace(index, what);
  const int components = accessorComponents(acc.type);
  if (components == 0) throw InputError(place + ": unknown accessor type " + std::to_string(acc.type));
  // An accessor backed by a bufferView is bounded by the file's bytes (checked by locate before
  // anything is allocated); one without (all zeros, or sparse) only by this limit.
  constexpr std::size_t kMaxUnbackedValues = std::size_t(1) << 26;
  if (acc.bufferView < 0 && acc.count > kMaxUnbackedValues / components)
    throw InputError(place + ": absurd size: " + std::to_string(acc.count) +
                     " elements without a bufferView");
  ElementBlock b;
  if (acc.bufferView >= 0)
    b = locate(model, acc.bufferView, acc.byteOffset, acc.count, acc.componentType, components, place);
  std::vector<T> out(acc.count * components, T(0));
  if (acc.bufferView >= 0) {
    const int csize = componentSize(acc.componentType);
    for (std::size_t i = 0; i < acc.count; ++i)
      for (int c = 0; c < components; ++c)
        out[i * components + c] = convert(
            readComponent(b.data + i * b.stride + c * csize, acc.componentType, acc.normalized),
            place, i);
  }
  if (acc.sparse.isSparse) {
    const auto& sp = acc.sparse;
    if (sp.count < 0 || static_cast<std::size_t>(sp.count) > acc.count)
      throw InputError(place + ": sparse count " + std::to_string(sp.count) + " exceeds count");
    ElementBlock ib = locate(model, sp.indices.bufferView, sp.indices.byteOffset, sp.count,
                             sp.indices.componentType, 1, place + " sparse indices");
    ElementBlock vb = locate(model, sp.values.bufferView, sp.values.byteOffset, sp.count,
                             acc.componentType, components, place + " sparse values");
    const int vsize = componentSize(acc.componentType);
    for (int s = 0; s < sp.count; ++s) {
      double di = readComponent(ib.data + s * ib.stride, sp.indices.componentType, false);
      if (di < 0 || di >= static_cast<double>(acc.count))
        throw InputError(place + ": sparse index " + std::to_string(static_cast<long long>(di)) +
                         " out of range");
      std::size_t i = static_cast<std::size_t>(di);
      for (int c = 0; c < components; ++c)
        out[i * components + c] =
            convert(readComponent(vb.data + s * vb.stride + c * vsize, acc.componentType,
                                  acc.normalized),
                    place, i);
    }
  }
  if (componentsOut) *componentsOut = components;
  return out;
}

}  // namespace

int accessorComponents(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

std::size_t accessorCount(const tinygltf::Model& model, int index, const std::string& what) {
  return checkedAccessor(model, index, what).count;
}

std::vector<float> readFloatAccessor(const tinygltf::Model& model, int index,
                                     const std::string& what, int expectedType, int* components) {
  const tinygltf::Accessor& acc = checkedAccessor(model, index, what);
  if (expectedType >= 0 && acc.type != expectedType)
    throw InputError(accessorPlace(index, what) + ": expected " +
                     std::to_string(accessorComponents(expectedType)) + " components, found " +
                     std::to_string(accessorComponents(acc.type)));
  return readAccessor<float>(model, index, what, components,
                             [](double v, const std::string& place, std::size_t i) {
                               if (!std::isfinite(v))
                                 throw InputError(place + ": element " + std::to_string(i) +
                                                  " is not a finite number (NaN or infinity)");
                               return static_cast<float>(v);
                             });
}

std::vector<uint32_t> readIndexAccessor(const tinygltf::Model& model, int index,
                                        const std::string& what, int* components) {
  const tinygltf::Accessor& acc = checkedAccessor(model, index, what);
  if (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
      acc.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
    throw InputError(accessorPlace(index, what) + ": expected integer components, found float");
  return readAccessor<uint32_t>(model, index, what, components,
                                [](double v, const std::string& place, std::size_t i) {
                                  if (v < 0)
                                    throw InputError(place + ": element " + std::to_string(i) +
                                                     " is negative");
                                  return static_cast<uint32_t>(v);
                                });
}

}  // namespace sm
