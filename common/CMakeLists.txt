# gnnav_common: what every stage shares and that is not part of the model: errors, atomic
# output, a JSON reader and writer, a terminal progress bar. Depends on the standard library only, so the
# runtime can link it too.
gnnav_library(gnnav_common common
  src/atomic_output.cpp
  src/json_value.cpp
  src/json_writer.cpp
  src/progress.cpp
  src/process_stats.cpp
  src/rng_jump.cpp
  src/rng_lanes.cpp
  src/utf8.cpp)
# The version (gnnav/common/version.h) is generated from the project's, so it is written once.
set(GNNAV_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/generated/include CACHE INTERNAL "")
configure_file(version.h.in ${GNNAV_GENERATED_INCLUDE}/gnnav/common/version.h @ONLY)
target_include_directories(gnnav_common PUBLIC $<BUILD_INTERFACE:${GNNAV_GENERATED_INCLUDE}>)
