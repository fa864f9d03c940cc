// Checks of the GLB container (header and chunk table) before any parser sees the bytes, so
// that a truncated or mislabelled file gets a precise message.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace sm {

enum class GltfContainer { Binary, Json };

/// Returns the container kind; throws InputError ("not glTF: ...", "truncated GLB: ...") when
/// the bytes are neither a well-formed GLB nor text starting with a JSON object.
GltfContainer checkGltfContainer(std::span<const uint8_t> bytes, const std::string& name);

}  // namespace sm
