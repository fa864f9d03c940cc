// The one translation unit that compiles tinygltf. Images are never decoded here: the loader
// keeps their encoded bytes (see gltf_load.cpp), so stb_image is not needed for glTF I/O.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include "io/tinygltf_config.h"
