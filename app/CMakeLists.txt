# Everything but the entry points goes into a library that the app tests link too.
file(GLOB_RECURSE CAGELAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# python: its module.
list(FILTER CAGELAB_APP_SOURCES EXCLUDE REGEX ".*/(main|bench_main)\\.cpp$|.*/app/python/.*")
add_library(cagelab_app STATIC ${CAGELAB_APP_SOURCES})
target_include_directories(cagelab_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cagelab_app PUBLIC cagelab::core_precompiled cagelab_render cagelab_gui_deps CLI11::CLI11
                                         nlohmann_json::nlohmann_json)
target_compile_definitions(cagelab_app PUBLIC CAGELAB_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets"
                                              CAGELAB_VERSION="${PROJECT_VERSION}")
# The heavy headers most of its files include, parsed once; and its files compiled in groups of ten
# (a unity build), which parses each group's headers once too.
target_precompile_headers(cagelab_app PRIVATE <Eigen/Dense> <nlohmann/json.hpp> <memory> <string> <vector>)
set_target_properties(cagelab_app PROPERTIES UNITY_BUILD ${CAGELAB_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 10)

add_executable(cagelab main.cpp)
target_link_libraries(cagelab PRIVATE cagelab_app)
set_target_properties(cagelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(cagelab-bench bench/bench_main.cpp)
target_link_libraries(cagelab-bench PRIVATE cagelab_app)
set_target_properties(cagelab-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The generator of the bundled default scene: `cagelab-make-default-scene [dir]` rewrites
# assets/character.obj and assets/cage.obj (see assets/README.md).
if(CAGELAB_BUILD_APP)
  add_executable(cagelab-make-default-scene ${CMAKE_SOURCE_DIR}/assets/generator/make_default_scene.cpp)
  target_link_libraries(cagelab-make-default-scene PRIVATE cagelab::core)
  target_compile_definitions(cagelab-make-default-scene PRIVATE CAGELAB_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
  # No fused multiply-add, so the files come out the same whatever the processor or optimisation level.
  target_compile_options(cagelab-make-default-scene PRIVATE -ffp-contract=off)
  set_target_properties(cagelab-make-default-scene PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# Scene import (assimp, zlib for binary FBX arrays, pugixml for Collada's XML) and glTF export (tinygltf).
# tinygltf comes first: Debian's libdraco (an assimp dependency) exports its own, older copy of
# tinygltf's symbols, and the first library in the link line wins them.
target_link_libraries(cagelab_app PUBLIC TinyGLTF::TinyGLTF assimp::assimp ZLIB::ZLIB pugixml::pugixml)

# The Python module `cagelab` (build/python/), built when pybind11 and Python's headers are installed.
add_subdirectory(python)
