find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per source folder; tests mirror the source tree.
function(eelab_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})  # "tests/support/..."
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

set(EELAB_TEST_DIRS "models;sim;api;cli;sweep;optimize;db;server" CACHE STRING "Test folders to build")
foreach(dir ${EELAB_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The layering of the sources (tests/layering/check_layers.py): every #include against the
# layers, and the checker itself on a made-up tree with one violation of each rule.
# Debian's python3 (install-deps.sh) before any other on PATH (pyenv shims and the like), so the
# build uses what a fresh machine has (scripts/check-deps.sh checks that).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layering.IncludesFollowTheLayers
         COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tests/layering/check_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME Layering.CheckerFindsEachKindOfViolation
         COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tests/layering/check_layers.py --self-test)
set_tests_properties(Layering.IncludesFollowTheLayers Layering.CheckerFindsEachKindOfViolation PROPERTIES LABELS unit)
