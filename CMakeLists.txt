cmake_minimum_required(VERSION 3.25)
project(eelab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EELAB_BUILD_TESTS "Build the unit tests" ON)
option(EELAB_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# Version: release from project(), commit from git at configure time ("unknown" outside a checkout).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE EELAB_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EELAB_GIT_COMMIT)
  set(EELAB_GIT_COMMIT "unknown")
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/eelab/version.hpp @ONLY)

add_compile_options(-Wall -Wextra -Wpedantic)

# models/: pure numerics, Eigen only.
add_library(eelab_models
  models/gait.cpp
  models/snake_model.cpp
  models/snake_newton_euler.cpp
  models/rov_model.cpp)
target_include_directories(eelab_models PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(eelab_models PUBLIC Eigen3::Eigen)

# sim/: integrators (SUNDIALS CVODES, Boost.Odeint), robot systems, the run driver.
add_library(eelab_sim
  sim/integrator.cpp
  sim/cvodes_integrator.cpp
  sim/odeint_integrator.cpp
  sim/snake_system.cpp
  sim/rov_system.cpp
  sim/run_spec.cpp
  sim/run_result.cpp
  sim/simulate.cpp)
target_link_libraries(eelab_sim PUBLIC eelab_models Boost::headers SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                                       SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
                                       SUNDIALS::sunnonlinsolfixedpoint_shared)

# api/: JSON <-> plain structs, validation, problem documents.
add_library(eelab_api
  api/problem.cpp
  api/field_reader.cpp
  api/run_request_json.cpp
  api/run_result_json.cpp
  api/version.cpp
  api/presets.cpp
  api/field_path.cpp)
target_include_directories(eelab_api PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(eelab_api PUBLIC eelab_sim nlohmann_json::nlohmann_json)

add_executable(eelab cli/main.cpp cli/simulate_command.cpp)
target_link_libraries(eelab PRIVATE eelab_api)

if(EELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EELAB_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
