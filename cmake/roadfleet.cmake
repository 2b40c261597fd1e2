# roadfleet_library(NAME DEPS ...): libs/<name> with include/ and src/, target roadfleet::<name>.
function(roadfleet_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(roadfleet_${name} STATIC ${sources})
  add_library(roadfleet::${name} ALIAS roadfleet_${name})
  target_include_directories(roadfleet_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(roadfleet_${name} PUBLIC ${ARG_DEPS})
  target_compile_options(roadfleet_${name} PRIVATE -Wall -Wextra)
endfunction()

# roadfleet_tests(NAME DEPS ...): one GoogleTest executable from tests/*.cpp.
function(roadfleet_tests name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE roadfleet::${name} ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name}_tests PRIVATE
    ROADFLEET_SHARED_DIR="${ROADFLEET_SHARED_DIR}"
    ROADFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# roadfleet_benchmark(NAME DEPS ...): Google Benchmark executable from bench/*.cpp.
function(roadfleet_benchmark name)
  if(NOT ROADFLEET_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(${name}_bench ${sources})
  target_link_libraries(${name}_bench PRIVATE roadfleet::${name} ${ARG_DEPS} benchmark::benchmark_main)
endfunction()
