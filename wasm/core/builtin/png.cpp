// The one translation unit that compiles stb_image_write.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>

#include "builtin/creature_texture.h"
#include "common/error.h"

namespace sm::builtin {

namespace {
void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  const auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}
}  // namespace

std::vector<uint8_t> encodePng(int width, int height, int channels,
                               const std::vector<uint8_t>& pixels) {
  SM_ASSERT(pixels.size() == static_cast<size_t>(width) * height * channels,
            "encodePng: pixel buffer size does not match");
  std::vector<uint8_t> out;
  const int ok = stbi_write_png_to_func(appendBytes, &out, width, height, channels,
                                        pixels.data(), width * channels);
  SM_ASSERT(ok != 0, "encodePng: stb_image_write failed");
  return out;
}

}  // namespace sm::builtin
