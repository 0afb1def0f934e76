# A robot stack's CMake project: builds against an installed gnnav (find_package), not this tree.
cmake_minimum_required(VERSION 3.25)
project(gnnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gnnav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gnnav::runtime gnnav::runtime_localization)
