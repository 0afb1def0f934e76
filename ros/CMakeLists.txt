# gnnav_ros: the ROS 1 object-search node (docs/ros.md). Optional: built when Debian's ROS 1
# packages are there (scripts/setup.sh installs them), skipped with a message otherwise. It
# links the runtime only, like any robot program. No catkin workspace is needed: the one
# service type of our own, srv/StartSearch.srv, is generated with gencpp and genpy, the
# generators catkin itself runs.
# Through pkg-config, which Debian's ROS packages ship: their CMake configs pull in catkin, which
# takes over the project (its own test targets, a package.xml parse with catkin_pkg).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GNNAV_ROS_DEPS QUIET IMPORTED_TARGET roscpp std_msgs std_srvs geometry_msgs nav_msgs visualization_msgs tf2_ros)
if(NOT GNNAV_ROS_DEPS_FOUND)
  message(STATUS "gnnav_ros: not built (ROS 1 roscpp, tf2_ros and the message packages not found; scripts/setup.sh installs them)")
  return()
endif()
find_program(GNNAV_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_program(GNNAV_GENSRV_PY gensrv_py.py PATHS /usr/lib/genpy NO_DEFAULT_PATH)
find_program(GNNAV_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GNNAV_GENCPP OR NOT GNNAV_GENSRV_PY)
  message(STATUS "gnnav_ros: not built (gencpp or genpy not found)")
  return()
endif()
message(STATUS "gnnav_ros: building the ROS 1 node")

# The service's C++ headers (include/gnnav_ros/StartSearch*.h) and its Python module
# (python/gnnav_ros/srv), as a catkin package named gnnav_ros would have them.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_srv ${CMAKE_CURRENT_SOURCE_DIR}/srv/StartSearch.srv)
set(_includes -Istd_msgs:/usr/share/std_msgs/msg)
add_custom_command(
  OUTPUT ${_gen}/include/gnnav_ros/StartSearch.h ${_gen}/python/gnnav_ros/srv/_StartSearch.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}/include/gnnav_ros ${_gen}/python/gnnav_ros/srv
  COMMAND ${GNNAV_ROS_PYTHON} ${GNNAV_GENCPP} ${_srv} -p gnnav_ros -o ${_gen}/include/gnnav_ros -e /usr/share/gencpp ${_includes}
  COMMAND ${GNNAV_ROS_PYTHON} ${GNNAV_GENSRV_PY} ${_srv} -p gnnav_ros -o ${_gen}/python/gnnav_ros/srv ${_includes}
  COMMAND ${GNNAV_ROS_PYTHON} ${GNNAV_GENSRV_PY} --initpy -p gnnav_ros -o ${_gen}/python/gnnav_ros/srv
  COMMAND ${CMAKE_COMMAND} -E touch ${_gen}/python/gnnav_ros/__init__.py
  DEPENDS ${_srv}
  COMMENT "gnnav_ros: generating the StartSearch service (gencpp, genpy)")
add_custom_target(gnnav_ros_interfaces DEPENDS ${_gen}/include/gnnav_ros/StartSearch.h)

# Two layers (search_core.h says why): the core in C++20 with gnnav, the ROS side in C++17.
add_library(gnnav_ros_core STATIC src/search_core.cpp)
target_include_directories(gnnav_ros_core PUBLIC src)
target_link_libraries(gnnav_ros_core PRIVATE gnnav::runtime_core gnnav::runtime_labels gnnav::runtime_planning gnnav::runtime_search)
gnnav_set_warnings(gnnav_ros_core)

add_library(gnnav_ros_node STATIC src/search_node.cpp)
add_dependencies(gnnav_ros_node gnnav_ros_interfaces)
target_include_directories(gnnav_ros_node PUBLIC src ${_gen}/include)
target_link_libraries(gnnav_ros_node PUBLIC gnnav_ros_core PkgConfig::GNNAV_ROS_DEPS)
gnnav_set_warnings(gnnav_ros_node)

add_executable(gnnav_ros src/main.cpp)
target_link_libraries(gnnav_ros PRIVATE gnnav_ros_node)
gnnav_set_warnings(gnnav_ros)
set_target_properties(gnnav_ros_node gnnav_ros PROPERTIES CXX_STANDARD 17)

# The layout rosrun and roslaunch look in: lib/gnnav_ros/ for the node, share/gnnav_ros/ for the
# package manifest and the service definition (ROS_PACKAGE_PATH=<prefix>/share).
include(GNUInstallDirs)
install(TARGETS gnnav_ros RUNTIME DESTINATION lib/gnnav_ros)
install(FILES package.xml DESTINATION share/gnnav_ros)
install(FILES ${_srv} DESTINATION share/gnnav_ros/srv)
install(DIRECTORY launch/ DESTINATION share/gnnav_ros/launch)
set(GNNAV_ROS_PYTHONPATH ${_gen}/python CACHE INTERNAL "Where the StartSearch service's Python module is (the ROS test)")
