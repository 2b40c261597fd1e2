# The files of `fleetctl solve` and `fleetctl export` (docs/formats.md "Offline solve" and
# "Profile exports"): the plain value types they are written from, the one writer, the
# section plot (SVG), ERD files, IRI at report intervals, GIS points.
# Sits above store (whose records it exports) and below pipeline (whose evaluation
# reads these files and whose results it is also written from). No DDS.
roadfleet_library(export DEPS roadfleet::geo roadfleet::roughness roadfleet::store roadfleet::vehicle nlohmann_json::nlohmann_json)
roadfleet_tests(export)
