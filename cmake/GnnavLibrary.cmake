# gnnav_library(TARGET ALIAS SOURCES...): a library of ours with its public headers in
# ./include (installed as they are), the gnnav:: alias and the warning policy: the few lines
# every stage and component would otherwise repeat.
function(gnnav_library target alias)
  add_library(${target} ${ARGN})
  add_library(gnnav::${alias} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  gnnav_set_warnings(${target})
endfunction()
