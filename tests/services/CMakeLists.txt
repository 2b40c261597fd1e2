# Service tests (label "services").
foreach(_dir store solver agent e2e faults)
  add_subdirectory(${_dir})
endforeach()
