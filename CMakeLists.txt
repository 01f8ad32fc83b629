cmake_minimum_required(VERSION 3.20)
project(CageLab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAGELAB_NATIVE "Optimise for this processor (-march=native)" ON)
option(CAGELAB_BUILD_APP "Build the viewer, command line and benchmark" ON)
option(CAGELAB_BUILD_TESTS "Build the tests" ON)
option(CAGELAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAGELAB_UNITY_BUILD "Compile the app library's files in groups (faster full builds)" ON)

add_compile_options(-Wall -Wextra)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(CAGELAB_NATIVE)
  add_compile_options(-march=native)
  # GCC 12's AVX-512 intrinsics initialise `_mm512_undefined_pd()` from itself (GCC bug 105593, fixed in
  # GCC 13), which makes Eigen's reductions and square roots warn "(may be) used uninitialized" inside
  # the intrinsics headers on AVX-512 machines.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endif()
# Vectorise the coordinate kernels' `#pragma omp simd` loops without the OpenMP runtime.
add_compile_options(-fopenmp-simd)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # clang (the sanitizer build, at -O1) reports every `omp simd` loop it does not vectorise.
  add_compile_options(-Wno-pass-failed)
endif()
if(CAGELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the research datasets live (read-only, never copied into the repository).
set(CAGELAB_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared test datasets")

add_subdirectory(third_party)

# ---- core: header-only, standard library + Eigen (+ tinyobjloader inside io/) ----
add_library(cagelab_core INTERFACE)
add_library(cagelab::core ALIAS cagelab_core)
target_include_directories(cagelab_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(cagelab_core INTERFACE Eigen3::Eigen cagelab_tinyobj Threads::Threads)
# The coordinate kernels' `#pragma omp simd` loops call sqrt: without errno it becomes a vector
# instruction (results are unchanged; this is not -ffast-math).
target_compile_options(cagelab_core INTERFACE -fno-math-errno)

# The same core with its heaviest functions compiled once (cagelab/precompiled.h): the application,
# the Python module and the tests link this, instead of compiling every kernel and reader again in each
# of their files. The header-only core stays complete on its own (the fuzzers and the default scene's
# generator use it).
file(GLOB CAGELAB_PRECOMPILED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/precompiled/*.cpp)
add_library(cagelab_core_precompiled STATIC ${CAGELAB_PRECOMPILED_SOURCES})
add_library(cagelab::core_precompiled ALIAS cagelab_core_precompiled)
target_link_libraries(cagelab_core_precompiled PUBLIC cagelab::core)
target_compile_definitions(cagelab_core_precompiled PUBLIC CAGELAB_PRECOMPILED)
set_target_properties(cagelab_core_precompiled PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it

if(CAGELAB_BUILD_APP)
  add_subdirectory(render)
  add_subdirectory(app)
endif()

if(CAGELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
