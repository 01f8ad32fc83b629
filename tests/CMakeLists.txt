# One Catch2 executable per test file, so each can be built and run alone: tests/core/*.cpp link only
# cagelab::core; tests/app/*.cpp link the app library; tests/cli/*.sh drive the built executables.
add_library(cagelab_catch_main OBJECT catch_main.cpp)
target_link_libraries(cagelab_catch_main PUBLIC Catch2::Catch2)

set(CAGELAB_TEST_DEFS CAGELAB_SHARED_DATA="${CAGELAB_SHARED_DATA}"
                      CAGELAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                      CAGELAB_ASSETS="${CMAKE_SOURCE_DIR}/assets")

# Catch2 and Eigen are parsed once per group of tests (same flags), not once per test file.
set(CAGELAB_TEST_PCH <catch2/catch.hpp> <Eigen/Dense> <string> <vector>)
# The first test of a group (named by `host_var`, empty at first) builds the headers; the rest reuse them.
macro(cagelab_test_pch name host_var)
  if(${host_var})
    target_precompile_headers(${name} REUSE_FROM ${${host_var}})
  else()
    target_precompile_headers(${name} PRIVATE ${CAGELAB_TEST_PCH})
    set(${host_var} ${name})
  endif()
endmacro()

add_custom_target(cagelab_core_tests)
file(GLOB CAGELAB_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
set(pch_host "")
foreach(src ${CAGELAB_CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE cagelab::core cagelab_catch_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${CAGELAB_TEST_DEFS})
  cagelab_test_pch(${name} pch_host)
  add_test(NAME core_${name} COMMAND ${name} --warn NoAssertions)
  add_dependencies(cagelab_core_tests ${name})
endforeach()

if(CAGELAB_BUILD_APP)
  file(GLOB CAGELAB_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  set(pch_host "")
  foreach(src ${CAGELAB_APP_TESTS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE cagelab_app cagelab_catch_main)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE ${CAGELAB_TEST_DEFS} CAGELAB_EXE="$<TARGET_FILE:cagelab>")
    cagelab_test_pch(${name} pch_host)
    add_dependencies(${name} cagelab)
    add_test(NAME app_${name} COMMAND ${name} --warn NoAssertions)
  endforeach()
  # Command-line tests: shell scripts that run the built executable. Exit 77 = skipped.
  file(GLOB CAGELAB_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(script ${CAGELAB_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:cagelab> ${CMAKE_CURRENT_SOURCE_DIR}/data
                                      ${CAGELAB_SHARED_DATA} ${CMAKE_SOURCE_DIR}/assets)
    set_tests_properties(cli_${name} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()
