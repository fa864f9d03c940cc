# SphereMorph: the C++ core, its command line and tests (native), or the core and its Embind
# bindings as a WebAssembly ES module for the page's worker (emcmake).
cmake_minimum_required(VERSION 3.20)
project(SphereMorph LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Header-only dependencies come from Debian's packages through one folder of symlinks, added as a
# SYSTEM include directory to both builds: a WASM build must never see /usr/include itself.
set(SM_SYSINC ${CMAKE_BINARY_DIR}/sysinc)
file(MAKE_DIRECTORY ${SM_SYSINC})
foreach(pair
    "Eigen=/usr/include/eigen3/Eigen"
    "unsupported=/usr/include/eigen3/unsupported"
    "nlohmann=/usr/include/nlohmann"
    "tiny_gltf.h=/usr/include/tiny_gltf.h"
    "stb_image.h=/usr/include/stb/stb_image.h"
    "stb_image_write.h=/usr/include/stb/stb_image_write.h")
  string(REPLACE "=" ";" kv ${pair})
  list(GET kv 0 link)
  list(GET kv 1 target)
  if(NOT EXISTS ${target})
    message(FATAL_ERROR "${target} is missing: run scripts/setup.sh (Debian packages "
                        "libeigen3-dev nlohmann-json3-dev libtinygltf-dev libstb-dev)")
  endif()
  if(NOT EXISTS ${SM_SYSINC}/${link})
    file(CREATE_LINK ${target} ${SM_SYSINC}/${link} SYMBOLIC)
  endif()
endforeach()

add_subdirectory(wasm)

if(NOT EMSCRIPTEN)
  enable_testing()
  add_subdirectory(tests)
endif()
