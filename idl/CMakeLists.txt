# roadfleet DDS types: C++ generated from roadfleet.idl by fastddsgen at build time
# (output in the build tree, never committed). No -typeobject: nothing here uses SQL
# content filters, and without it Cyclone DDS interop needs no type-object tweaks.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/roadfleet.idl)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_gen_sources
  ${_gen_dir}/roadfleet.cxx
  ${_gen_dir}/roadfleetPubSubTypes.cxx)
set(_gen_headers
  ${_gen_dir}/roadfleet.h
  ${_gen_dir}/roadfleetPubSubTypes.h)

add_custom_command(
  OUTPUT ${_gen_sources} ${_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${_gen_dir} ${_idl}
  DEPENDS ${_idl}
  COMMENT "fastddsgen roadfleet.idl"
  VERBATIM)

add_library(roadfleet_idl STATIC ${_gen_sources} ${_gen_headers})
add_library(roadfleet::idl ALIAS roadfleet_idl)
# Consumers include "roadfleet.h" / "roadfleetPubSubTypes.h" (namespace fleet).
target_include_directories(roadfleet_idl SYSTEM PUBLIC ${_gen_dir})
target_link_libraries(roadfleet_idl PUBLIC fastrtps fastcdr)
target_compile_features(roadfleet_idl PUBLIC cxx_std_20)
set_target_properties(roadfleet_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(roadfleet_idl PRIVATE -w)
