# gnnav_common: what every stage shares and that is not part of the model: errors, atomic
# output, a JSON writer, a terminal progress bar. Depends on the standard library only, so the
# runtime can link it too.
add_library(gnnav_common
  src/atomic_output.cpp
  src/json_writer.cpp
  src/progress.cpp
  src/process_stats.cpp)
add_library(gnnav::common ALIAS gnnav_common)
target_include_directories(gnnav_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
gnnav_set_warnings(gnnav_common)
