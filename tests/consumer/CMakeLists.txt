# A robot stack's CMake project: builds against an installed gnnav (find_package), not this tree.
# GNNAV_CONSUMER_COMPONENTS: the components asked for; "core" links gnnav::runtime_core alone.
cmake_minimum_required(VERSION 3.25)
project(gnnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(GNNAV_CONSUMER_COMPONENTS "core" CACHE STRING "The gnnav components to find and use")
find_package(gnnav 0.1 REQUIRED COMPONENTS ${GNNAV_CONSUMER_COMPONENTS})
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gnnav::runtime_core)
if(NOT GNNAV_CONSUMER_COMPONENTS STREQUAL "core")
  target_compile_definitions(consumer PRIVATE GNNAV_CONSUMER_ALL)
  target_link_libraries(consumer PRIVATE gnnav::runtime_labels gnnav::runtime_localization gnnav::runtime_planning
    gnnav::runtime_maps gnnav::runtime_tasks gnnav::runtime_robot gnnav::runtime_search)
endif()
