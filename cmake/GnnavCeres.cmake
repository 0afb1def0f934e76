# gnnav_link_ceres(target): Ceres as a PRIVATE dependency of `target`, through the shared
# libceres rather than the static libceres.a that Debian's CeresConfig imports.
#
# Why: the static library's objects carry out-of-line copies of Eigen's inline functions, built
# for SSE2's 16-byte alignment (aligned_malloc as plain malloc), and in a static link the first
# copy the linker meets serves every caller in the program. gnnav's code is built for 64-byte
# alignment (models/CMakeLists.txt), so a matrix allocated through Ceres's copy and freed by
# gnnav's own inline code breaks the heap: the installed consumer test crashed so, once the
# trainer's ops grew and the compiler stopped inlining one allocation. The shared library
# exports only Ceres's own API and keeps its Eigen to itself.
find_package(Ceres REQUIRED)
find_library(GNNAV_CERES_SHARED NAMES libceres.so libceres.so.3 DOC "the shared Ceres library")
if(NOT GNNAV_CERES_SHARED)
  message(WARNING "gnnav: no shared libceres; linking Ceres::ceres, whose static objects may clash with gnnav's Eigen")
endif()

function(gnnav_link_ceres target)
  if(GNNAV_CERES_SHARED)
    target_include_directories(${target} SYSTEM PRIVATE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
    target_link_libraries(${target} PRIVATE "${GNNAV_CERES_SHARED}" glog::glog Eigen3::Eigen)
  else()
    target_link_libraries(${target} PRIVATE Ceres::ceres)
  endif()
endfunction()
