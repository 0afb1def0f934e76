# gnnav_runtime_robot: the optional robot-description component of the runtime. It reads a URDF
# once (camera pose, base footprint, arm reach, lift range) and is the only runtime part that
# needs urdfdom, so robots configured by hand link gnnav::runtime_core alone. urdfdom is PRIVATE:
# the public header uses Eigen only.
#
# Debian's liburdfdom-dev ships a working config (/usr/lib/<arch>/urdfdom/cmake) that defines
# urdfdom::urdfdom_model and pulls in console_bridge and urdfdom_headers; fall back to plain
# find_path/find_library for installs without it.
find_package(urdfdom CONFIG QUIET)
if(TARGET urdfdom::urdfdom_model)
  set(GNNAV_URDFDOM_LIBS urdfdom::urdfdom_model CACHE INTERNAL "urdfdom's targets (the tests link them too)")
  # The source includes console_bridge directly (to capture urdfdom's error messages).
  if(TARGET console_bridge::console_bridge)
    set(GNNAV_URDFDOM_LIBS urdfdom::urdfdom_model console_bridge::console_bridge CACHE INTERNAL "")
  endif()
else()
  find_path(GNNAV_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h REQUIRED)
  find_path(GNNAV_URDFDOM_HEADERS_INCLUDE_DIR urdf_model/model.h REQUIRED)
  find_path(GNNAV_CONSOLE_BRIDGE_INCLUDE_DIR console_bridge/console.h REQUIRED)
  find_library(GNNAV_URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
  find_library(GNNAV_CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
  add_library(gnnav_urdfdom INTERFACE)
  target_include_directories(gnnav_urdfdom SYSTEM INTERFACE ${GNNAV_URDFDOM_INCLUDE_DIR}
    ${GNNAV_URDFDOM_HEADERS_INCLUDE_DIR} ${GNNAV_CONSOLE_BRIDGE_INCLUDE_DIR})
  target_link_libraries(gnnav_urdfdom INTERFACE ${GNNAV_URDFDOM_MODEL_LIBRARY}
    ${GNNAV_CONSOLE_BRIDGE_LIBRARY})
  set(GNNAV_URDFDOM_LIBS gnnav_urdfdom CACHE INTERNAL "")
endif()

gnnav_library(gnnav_runtime_robot runtime_robot src/robot_description.cpp)
target_link_libraries(gnnav_runtime_robot PUBLIC gnnav::runtime_core PRIVATE ${GNNAV_URDFDOM_LIBS})
