cmake_minimum_required(VERSION 3.22)
project(roadfleet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Every part below is required: a missing package or directory is a configure error, never
# a smaller build. The two options are explicit opt-outs (default ON; CI uses the defaults).
option(ROADFLEET_BUILD_DDS "Build the DDS transport, services, fleetctl's DDS commands and interop tests" ON)
option(ROADFLEET_BUILD_BENCHMARKS "Build Google Benchmark executables" ON)

list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math interpolators
if(ROADFLEET_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(ROADFLEET_BUILD_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_package(CycloneDDS REQUIRED)  # independent DDS peer of the interop and e2e tests (cyclonedds-dev)
endif()

include(CTest)
include(GoogleTest)
include(roadfleet)

# Libraries in dependency order: each depends only on those above it.
set(ROADFLEET_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE PATH "Root holding tests/data and config/paper")
set(ROADFLEET_LIBS signal yaml_file vehicle road paper simulation inverse roughness optim consensus passfile geo sqlite store export scenario campaign pipeline)
foreach(lib IN LISTS ROADFLEET_LIBS)
  add_subdirectory(libs/${lib})
endforeach()

if(ROADFLEET_BUILD_DDS)
  foreach(dir idl libs/transport services/common services/vehicle-agent services/fleet-solver services/profile-store
              services/fleet-web services/discovery-server)
    add_subdirectory(${dir})
  endforeach()
endif()

foreach(dir tools/fleetctl tools/studies tests)
  add_subdirectory(${dir})
endforeach()
