# tests/core/*.cpp link only the core (cagelab::core_precompiled; the header-only core under the
# sanitizers); tests/app/*.cpp link the app library; tests/cli/*.sh drive the built executables.
add_library(cagelab_catch_main OBJECT catch_main.cpp)
target_link_libraries(cagelab_catch_main PUBLIC Catch2::Catch2)
target_compile_options(cagelab_catch_main PRIVATE -O0)  # Catch2's runner: no loop worth optimising, slow to optimise

set(CAGELAB_TEST_DEFS CAGELAB_SHARED_DATA="${CAGELAB_SHARED_DATA}"
                      CAGELAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                      CAGELAB_ASSETS="${CMAKE_SOURCE_DIR}/assets")

# Two Catch2 executables, each a unity build (its files compiled in groups, so Catch2, Eigen and the
# project's headers are parsed a few times instead of once per file): cagelab_core_tests (tests/core,
# links only the core) and cagelab_app_tests (tests/app, links the app library). ctest still runs every
# test file on its own, through the tag Catch gives each test from its file name ("[#test_read_obj]").
set(CAGELAB_TEST_PCH <catch2/catch.hpp> <Eigen/Dense> <string> <vector>)
# Test cases tagged [heavy] (whole real datasets through slow pipelines, or a second pass over code
# paths another case of the file covers) run in the optimised build only; under the sanitizers the
# same code paths are covered by the smaller cases.
set(CAGELAB_TEST_FILTER_EXTRA "")
if(CAGELAB_SANITIZE)
  set(CAGELAB_TEST_FILTER_EXTRA "~[heavy]")
endif()
# cagelab_test_executable(NAME PREFIX GROUP FILES... [GROUP FILES...]...): one unity group per GROUP
# (with CAGELAB_UNITY_BUILD), so that files which compile the same heavy kernels share one compilation.
function(cagelab_test_executable name prefix)
  set(sources "")
  set(group "")
  foreach(arg ${ARGN})
    if(arg MATCHES "^GROUP=(.*)$")
      set(group ${CMAKE_MATCH_1})
      continue()
    endif()
    list(APPEND sources ${arg})
    set_source_files_properties(${arg} PROPERTIES UNITY_GROUP ${name}_${group})
  endforeach()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${CAGELAB_TEST_DEFS})
  target_precompile_headers(${name} PRIVATE ${CAGELAB_TEST_PCH})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${CAGELAB_UNITY_BUILD} UNITY_BUILD_MODE GROUP)
  foreach(src ${sources})
    get_filename_component(test ${src} NAME_WE)
    add_test(NAME ${prefix}_${test} COMMAND ${name} "[#${test}]${CAGELAB_TEST_FILTER_EXTRA}" --filenames-as-tags --warn NoAssertions)
    # A file whose tag matches nothing would otherwise pass with no test run. A test case that cannot run
    # here (CAGELAB_SKIP in test_skip.h) makes the run exit 77 when nothing failed: the file shows as skipped.
    set_tests_properties(${prefix}_${test} PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched"
                                                      SKIP_RETURN_CODE 77)
  endforeach()
endfunction()

# The core tests in three groups (their kernels come compiled once from cagelab::core_precompiled): the
# files that bind every type of the table, the kernels' own tests, and the rest (files, meshes, tracks).
# Every file of tests/core must be in one of them. The sanitizer build (below) tests the header-only core.
set(CAGELAB_CORE_BIND_TESTS test_binding test_cage_gen test_coord_types test_coords_real_data test_fit_pose
                            test_frame_export test_stream_bind test_value_limits)
set(CAGELAB_CORE_KERNEL_TESTS test_bounded_biharmonic test_green test_harmonic test_local_barycentric
                              test_max_entropy test_max_likelihood test_mean_value test_metrics
                              test_quad_mean_value test_simd_math test_somigliana test_triquad_green)
# Under the sanitizers (unless CAGELAB_SANITIZE_ALL): not the whole-table and real-data tests, whose code
# paths are each kernel's own tests' (and slow there); the other files all are.
option(CAGELAB_SANITIZE_ALL "With CAGELAB_SANITIZE: build every core test, not only the lean set" OFF)
set(CAGELAB_CORE_UNSANITIZED test_coord_types test_coords_real_data)
file(GLOB CAGELAB_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
set(bind_files "")
set(kernel_files "")
set(other_files "")
foreach(src ${CAGELAB_CORE_TESTS})
  get_filename_component(test ${src} NAME_WE)
  if(CAGELAB_SANITIZE AND NOT CAGELAB_SANITIZE_ALL AND test IN_LIST CAGELAB_CORE_UNSANITIZED)
    continue()
  endif()
  if(test IN_LIST CAGELAB_CORE_BIND_TESTS)
    list(APPEND bind_files ${src})
  elseif(test IN_LIST CAGELAB_CORE_KERNEL_TESTS)
    list(APPEND kernel_files ${src})
  else()
    list(APPEND other_files ${src})
  endif()
endforeach()
if(CAGELAB_SANITIZE)
  # The header-only core (the other build tests the precompiled one), its kernels compiled once in one
  # group: split in two (bind users and kernel tests), each half compiled them again.
  cagelab_test_executable(cagelab_core_tests core GROUP=kernels ${bind_files} ${kernel_files} GROUP=files ${other_files})
  target_link_libraries(cagelab_core_tests PRIVATE cagelab::core cagelab_catch_main)
else()
  cagelab_test_executable(cagelab_core_tests core GROUP=bind ${bind_files} GROUP=kernels ${kernel_files}
                          GROUP=files ${other_files})
  target_link_libraries(cagelab_core_tests PRIVATE cagelab::core_precompiled cagelab_catch_main)
endif()

if(CAGELAB_BUILD_APP)
  file(GLOB CAGELAB_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  # Two groups of the app tests, one per core: the first half of the files and the second.
  list(LENGTH CAGELAB_APP_TESTS n)
  math(EXPR half "${n} / 2")
  list(SUBLIST CAGELAB_APP_TESTS 0 ${half} app_first)
  list(SUBLIST CAGELAB_APP_TESTS ${half} -1 app_second)
  cagelab_test_executable(cagelab_app_tests app GROUP=a ${app_first} GROUP=b ${app_second})
  target_link_libraries(cagelab_app_tests PRIVATE cagelab_app cagelab_catch_main)
  target_compile_definitions(cagelab_app_tests PRIVATE CAGELAB_EXE="$<TARGET_FILE:cagelab>")
  add_dependencies(cagelab_app_tests cagelab)
  # Command-line tests: shell scripts that run the built executable. Exit 77 = skipped.
  file(GLOB CAGELAB_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  list(FILTER CAGELAB_CLI_TESTS EXCLUDE REGEX ".*/check_lib\\.sh$")  # sourced by the tests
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

# The longest tests start first, so that none of them runs alone at the end while the other core waits.
foreach(t cli_bench_csv cli_deform_streams core_test_cage_gen core_test_local_barycentric core_test_stream_bind
          core_test_green core_test_mean_value cli_every_coord_type cli_cage core_test_bounded_biharmonic)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST 100)
  endif()
endforeach()
