# Service tests (label "services").
foreach(_dir store solver agent e2e faults hostile load scaleout)
  add_subdirectory(${_dir})
endforeach()
