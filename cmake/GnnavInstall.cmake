# Installs what a robot stack builds against and exports it as the CMake package `gnnav`:
#   find_package(gnnav REQUIRED [COMPONENTS labels robot localization maps tasks])
#   target_link_libraries(app PRIVATE gnnav::runtime [gnnav::runtime_labels ...])
# The trainer and the dataset stage are not part of the package: the robot never needs them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Exported under gnnav:: with short names (gnnav::runtime, not gnnav::gnnav_runtime).
set(_gnnav_exported common names models runtime)
foreach(component labels robot localization maps planning tasks)
  if(TARGET gnnav_runtime_${component})
    list(APPEND _gnnav_exported runtime_${component})
  endif()
endforeach()
if(TARGET gnnav_runtime_maps_core)
  set_target_properties(gnnav_runtime_maps_core PROPERTIES EXPORT_NAME runtime_planning)
endif()
set(_gnnav_targets)
foreach(name ${_gnnav_exported})
  if(TARGET gnnav_${name})
    set_target_properties(gnnav_${name} PROPERTIES EXPORT_NAME ${name})
    list(APPEND _gnnav_targets gnnav_${name})
  endif()
endforeach()
if(TARGET gnnav_runtime_maps_core)
  list(APPEND _gnnav_targets gnnav_runtime_maps_core)
endif()
if(TARGET gnnav_urdfdom)
  list(APPEND _gnnav_targets gnnav_urdfdom)
endif()

install(TARGETS ${_gnnav_targets} EXPORT gnnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir common/include names/include models/include runtime/include runtime/labels/include
            runtime/robot/include runtime/localization/include runtime/maps/include runtime/tasks/include)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(EXPORT gnnavTargets NAMESPACE gnnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnnav)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gnnavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gnnavConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnnav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gnnavConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gnnavConfig.cmake ${PROJECT_BINARY_DIR}/gnnavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnnav)
