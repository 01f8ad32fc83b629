# tests/core/*.cpp link only cagelab::core; tests/app/*.cpp link the app library; tests/cli/*.sh drive
# the built executables.
add_library(cagelab_catch_main OBJECT catch_main.cpp)
target_link_libraries(cagelab_catch_main PUBLIC Catch2::Catch2)

set(CAGELAB_TEST_DEFS CAGELAB_SHARED_DATA="${CAGELAB_SHARED_DATA}"
                      CAGELAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                      CAGELAB_ASSETS="${CMAKE_SOURCE_DIR}/assets")

# Two Catch2 executables, each a unity build (its files compiled in groups, so Catch2, Eigen and the
# project's headers are parsed a few times instead of once per file): cagelab_core_tests (tests/core,
# links only the core) and cagelab_app_tests (tests/app, links the app library). ctest still runs every
# test file on its own, through the tag Catch gives each test from its file name ("[#test_read_obj]").
set(CAGELAB_TEST_PCH <catch2/catch.hpp> <Eigen/Dense> <string> <vector>)
# Test cases tagged [heavy] (whole real datasets through slow pipelines) run in the optimised build
# only; under the sanitizers the same code paths are covered by the smaller cases.
set(CAGELAB_TEST_FILTER_EXTRA "")
if(CAGELAB_SANITIZE)
  set(CAGELAB_TEST_FILTER_EXTRA "~[heavy]")
endif()
macro(cagelab_test_executable name sources prefix)
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${CAGELAB_TEST_DEFS})
  target_precompile_headers(${name} PRIVATE ${CAGELAB_TEST_PCH})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${CAGELAB_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 5)
  foreach(src ${sources})
    get_filename_component(test ${src} NAME_WE)
    add_test(NAME ${prefix}_${test} COMMAND ${name} "[#${test}]${CAGELAB_TEST_FILTER_EXTRA}" --filenames-as-tags --warn NoAssertions)
    # A file whose tag matches nothing would otherwise pass with no test run. A test case that cannot run
    # here (CAGELAB_SKIP in test_skip.h) makes the run exit 77 when nothing failed: the file shows as skipped.
    set_tests_properties(${prefix}_${test} PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched"
                                                      SKIP_RETURN_CODE 77)
  endforeach()
endmacro()

file(GLOB CAGELAB_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
cagelab_test_executable(cagelab_core_tests "${CAGELAB_CORE_TESTS}" core)
target_link_libraries(cagelab_core_tests PRIVATE cagelab::core cagelab_catch_main)

if(CAGELAB_BUILD_APP)
  file(GLOB CAGELAB_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  cagelab_test_executable(cagelab_app_tests "${CAGELAB_APP_TESTS}" app)
  target_link_libraries(cagelab_app_tests PRIVATE cagelab_app cagelab_catch_main)
  target_compile_definitions(cagelab_app_tests PRIVATE CAGELAB_EXE="$<TARGET_FILE:cagelab>")
  add_dependencies(cagelab_app_tests cagelab)
  # Command-line tests: shell scripts that run the built executable. Exit 77 = skipped.
  file(GLOB CAGELAB_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(script ${CAGELAB_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:cagelab> ${CMAKE_CURRENT_SOURCE_DIR}/data
                                      ${CAGELAB_SHARED_DATA} ${CMAKE_SOURCE_DIR}/assets)
    set_tests_properties(cli_${name} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()

# The Python module's tests (tests/python/test_*.py, Python's unittest through run.py), each run by
# Debian's interpreter against the built module (PYTHONPATH=build/python) and command line. Exit 77 = skipped.
if(TARGET cagelab_python)
  file(GLOB CAGELAB_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(script ${CAGELAB_PYTHON_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME python_${name} COMMAND ${CAGELAB_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run.py ${name})
    set_tests_properties(python_${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT
      "PYTHONPATH=$<TARGET_FILE_DIR:cagelab_python>;CAGELAB_EXE=$<TARGET_FILE:cagelab>;CAGELAB_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;CAGELAB_ASSETS=${CMAKE_SOURCE_DIR}/assets")
  endforeach()
endif()
