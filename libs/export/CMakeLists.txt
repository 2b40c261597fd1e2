# The files of `fleetctl solve` and `fleetctl export` (docs/formats.md "Offline solve"): the
# plain value types they are written from, the one writer, the section plot (SVG).
# Sits above store (whose records it exports) and below pipeline (whose evaluation
# reads these files and whose results it is also written from). No DDS.
roadfleet_library(export DEPS roadfleet::geo roadfleet::store roadfleet::vehicle nlohmann_json::nlohmann_json)
roadfleet_tests(export)
