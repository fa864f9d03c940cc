find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/native/*.cpp)
add_executable(spheremorph_tests ${SM_TEST_SOURCES})
target_link_libraries(spheremorph_tests PRIVATE spheremorph_core GTest::gtest_main)
target_compile_definitions(spheremorph_tests PRIVATE
  SM_CHARACTERS_DIR="${CMAKE_SOURCE_DIR}/../shared/characters"
  SM_PAIRS_DIR="${CMAKE_SOURCE_DIR}/tests/pairs"
  SM_CLI="$<TARGET_FILE:spheremorph>")
# The timeout guards against hangs; it is not a speed figure (speed is the bench's). The slowest
# case, quadruped<->hexapod by suggest-pairs with its failing alignment attempts, took 526 s and
# then more than 600 s under CI's two parallel tests.
gtest_discover_tests(spheremorph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)
add_dependencies(spheremorph_tests spheremorph)  # test_cli.cpp runs the command line
