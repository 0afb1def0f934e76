# gnnav_runtime_maps: ROS map_server maps in (map_io.h) and PNG pictures of a search out
# (search_picture.h), on gnnav::runtime_planning's grid. The only runtime part that needs
# OpenCV and yaml-cpp, which stay PRIVATE (the public headers are free of both).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)  # the map YAML, read as map_server reads it
gnnav_library(gnnav_runtime_maps runtime_maps src/map_io.cpp src/search_picture.cpp)
target_link_libraries(gnnav_runtime_maps PUBLIC gnnav::runtime_planning PRIVATE ${OpenCV_LIBS} yaml-cpp)
