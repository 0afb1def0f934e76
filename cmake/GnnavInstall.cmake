# Installs what a robot stack builds against and exports it as the CMake package `gnnav`:
#   find_package(gnnav REQUIRED [COMPONENTS core labels robot localization planning maps tasks search])
#   target_link_libraries(app PRIVATE gnnav::runtime_core [gnnav::runtime_labels ...])
# A component is a folder of runtime/ and a target of the same name (runtime/search ->
# gnnav::runtime_search); core is runtime/core with the two libraries below it (common, models).
# The trainer and the dataset stage are not part of the package: the robot never needs them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One export set per component (gnnavTargets-<component>.cmake), so a consumer loads, and finds
# the dependencies of, only the components it asks for. Targets are exported under gnnav:: with
# short names (gnnav::runtime_core, not gnnav::gnnav_runtime_core).
set(_gnnav_component_core common models runtime_core)
set(_gnnav_component_labels names runtime_labels)
set(_gnnav_component_robot runtime_robot urdfdom)
set(_gnnav_component_localization runtime_localization)
set(_gnnav_component_planning runtime_planning)
set(_gnnav_component_maps runtime_maps)
set(_gnnav_component_tasks runtime_tasks)
set(_gnnav_component_search runtime_search)
set(GNNAV_INSTALLED_COMPONENTS)
foreach(component core labels robot localization planning maps tasks search)
  set(_targets)
  foreach(name ${_gnnav_component_${component}})
    if(TARGET gnnav_${name})
      set_target_properties(gnnav_${name} PROPERTIES EXPORT_NAME ${name})
      list(APPEND _targets gnnav_${name})
    endif()
  endforeach()
  if(NOT _targets)
    continue()
  endif()
  list(APPEND GNNAV_INSTALLED_COMPONENTS ${component})
  install(TARGETS ${_targets} EXPORT gnnavTargets-${component}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT gnnavTargets-${component} FILE gnnavTargets-${component}.cmake NAMESPACE gnnav::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnnav)
endforeach()
foreach(dir common/include names/include models/include runtime/core/include runtime/labels/include runtime/robot/include
            runtime/localization/include runtime/planning/include runtime/maps/include runtime/tasks/include runtime/search/include)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()

install(DIRECTORY ${GNNAV_GENERATED_INCLUDE}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gnnavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gnnavConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnnav)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gnnavConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gnnavConfig.cmake ${PROJECT_BINARY_DIR}/gnnavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnnav)

# A tree built with GNNAV_NATIVE carries this machine's instruction set (AVX-512 here): say so at
# install time, since the robot's CPU is usually another.
if(GNNAV_NATIVE)
  install(CODE "message(WARNING \"gnnav: this tree was built with GNNAV_NATIVE=ON (-march=native); the installed libraries run only on CPUs with this machine's instruction set. Configure without -DGNNAV_NATIVE=ON (the default is -march=${GNNAV_ARCH}) for a robot.\")")
endif()
