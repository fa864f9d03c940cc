# The core library: every stage under core/, plain C++20, no Emscripten headers.
file(GLOB_RECURSE SM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(spheremorph_core STATIC ${SM_CORE_SOURCES})
# The exact predicates need every product rounded on its own: no fused multiply-add contraction.
set_source_files_properties(core/mesh/predicates.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(spheremorph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_include_directories(spheremorph_core SYSTEM PUBLIC ${SM_SYSINC})
target_compile_definitions(spheremorph_core PUBLIC EIGEN_MPL2_ONLY)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(spheremorph_core PRIVATE -Wall -Wextra -Wno-sign-compare)
endif()

if(EMSCRIPTEN)
  # Emscripten's JS optimizer needs Debian's node modules (acorn).
  set(CMAKE_CXX_LINKER_LAUNCHER ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
  target_compile_options(spheremorph_core PUBLIC -fwasm-exceptions -msimd128)
  add_executable(spheremorph_wasm bindings/embind.cpp)
  target_link_libraries(spheremorph_wasm PRIVATE spheremorph_core)
  set(SM_WASM_OUT ${CMAKE_SOURCE_DIR}/web/generated CACHE PATH "Where the WASM module is written")
  set_target_properties(spheremorph_wasm PROPERTIES
    OUTPUT_NAME spheremorph SUFFIX ".mjs" RUNTIME_OUTPUT_DIRECTORY ${SM_WASM_OUT})
  target_link_options(spheremorph_wasm PRIVATE
    --bind -fwasm-exceptions -sMODULARIZE=1 -sEXPORT_ES6=1 -sALLOW_MEMORY_GROWTH=1
    -sMAXIMUM_MEMORY=2GB -sENVIRONMENT=web,worker,node -sEXPORT_NAME=createSphereMorph)
else()
  add_executable(spheremorph cli/main.cpp cli/bench.cpp)
  target_link_libraries(spheremorph PRIVATE spheremorph_core)
  set_target_properties(spheremorph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
