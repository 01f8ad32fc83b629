# The Python module `cagelab` over the core (cagelab::core_precompiled), built into build/python/ for
# Debian's interpreter (/usr/bin/python3, found by FindPython; never the first python3 on the PATH),
# with pybind11 and numpy from Debian. Skipped when either is missing.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the cagelab module is built for")
find_package(Python 3 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module: skipped (install pybind11-dev and python3-dev: third_party/install-deps.sh)")
  return()
endif()

# NO_EXTRAS: no link-time optimisation or stripping.
pybind11_add_module(cagelab_python MODULE NO_EXTRAS module.cpp py_mesh.cpp py_binding.cpp py_animation.cpp
                    py_compare.cpp py_cage_gen.cpp)
target_link_libraries(cagelab_python PRIVATE cagelab::core_precompiled)
# Bindings only (the kernels come compiled from cagelab::core_precompiled): -O1 builds them sooner.
target_compile_options(cagelab_python PRIVATE $<$<CONFIG:Release>:-O1>)
target_include_directories(cagelab_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set_target_properties(cagelab_python PROPERTIES OUTPUT_NAME cagelab LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_definitions(cagelab_python PRIVATE CAGELAB_VERSION="${PROJECT_VERSION}")
# pybind11 and Eigen parsed once for the module's six files.
target_precompile_headers(cagelab_python PRIVATE <pybind11/numpy.h> <pybind11/pybind11.h> <pybind11/stl/filesystem.h>
                          <Eigen/Dense>)
# For the tests (tests/CMakeLists.txt).
set(CAGELAB_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")
