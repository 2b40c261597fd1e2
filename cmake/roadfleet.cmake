# Helpers for libs/<name>. Every part they are asked for is required: a library, test or
# benchmark directory without sources is a configure error, never silently left out.

# _roadfleet_sources(OUT DIR WHAT): the *.cpp under DIR of the current libs/<name>; fatal when none.
function(_roadfleet_sources out dir what)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    message(FATAL_ERROR "${rel}: no *.cpp sources for the ${what}")
  endif()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

# roadfleet_library(NAME DEPS ...): libs/<name> with include/ and src/, target roadfleet::<name>.
function(roadfleet_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  _roadfleet_sources(sources src "library roadfleet::${name}")
  add_library(roadfleet_${name} STATIC ${sources})
  add_library(roadfleet::${name} ALIAS roadfleet_${name})
  target_include_directories(roadfleet_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(roadfleet_${name} PUBLIC ${ARG_DEPS})
  target_compile_options(roadfleet_${name} PRIVATE -Wall -Wextra)
endfunction()

# roadfleet_tests(NAME DEPS ...): one GoogleTest executable from tests/*.cpp.
function(roadfleet_tests name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  _roadfleet_sources(sources tests "tests ${name}_tests")
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE roadfleet::${name} ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name}_tests PRIVATE
    ROADFLEET_SHARED_DIR="${ROADFLEET_SHARED_DIR}"
    ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# roadfleet_benchmark(NAME DEPS ...): Google Benchmark executable from bench/*.cpp
# (none when ROADFLEET_BUILD_BENCHMARKS is OFF).
function(roadfleet_benchmark name)
  if(NOT ROADFLEET_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  _roadfleet_sources(sources bench "benchmark ${name}_bench")
  add_executable(${name}_bench ${sources})
  target_link_libraries(${name}_bench PRIVATE roadfleet::${name} ${ARG_DEPS} benchmark::benchmark_main)
endfunction()
