# Cross-component tests. The DDS ones (interop, services) are part of the DDS build.
if(ROADFLEET_BUILD_DDS)
  add_subdirectory(interop)
  add_subdirectory(services)
  add_subdirectory(web)
  add_subdirectory(security)
  add_subdirectory(deploy)
endif()
add_subdirectory(cli)
