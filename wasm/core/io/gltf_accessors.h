// Reading glTF accessors into flat arrays, with every bound checked against the buffers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/tinygltf_config.h"

namespace sm {

/// Component count of an accessor type (SCALAR 1 ... MAT4 16).
int accessorComponents(int type);

/// Reads accessor `index` as floats (normalized integers are mapped to [0,1] / [-1,1], others
/// converted), `components` per element, sparse substitution applied. `what` names the use in
/// messages ("POSITION of mesh 'Body' primitive 0"). Throws InputError if the index is invalid,
/// the type is not `expectedType` (when >= 0), a bound is exceeded or a value is not finite.
std::vector<float> readFloatAccessor(const tinygltf::Model& model, int index,
                                     const std::string& what, int expectedType = -1,
                                     int* components = nullptr);

/// Reads an integer accessor (indices, JOINTS_n) as uint32.
std::vector<uint32_t> readIndexAccessor(const tinygltf::Model& model, int index,
                                        const std::string& what, int* components = nullptr);

/// Element count of accessor `index` (checked to exist).
std::size_t accessorCount(const tinygltf::Model& model, int index, const std::string& what);

}  // namespace sm
