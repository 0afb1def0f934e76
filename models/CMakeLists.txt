# gnnav_models: where training and the runtime meet. The model config, the parameter layout,
# the plain forward pass (written once, run by both), the safetensors model file and the word
# vectors. Depends on Eigen (and gnnav_common) only, so the robot can link it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
add_library(gnnav_models
  src/json_value.cpp
  src/message_graph.cpp
  src/model_config.cpp
  src/model_file.cpp
  src/ops.cpp
  src/parameters.cpp
  src/safetensors.cpp
  src/word_vectors.cpp)
add_library(gnnav::models ALIAS gnnav_models)
target_include_directories(gnnav_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gnnav_models PUBLIC gnnav::common Eigen3::Eigen OpenMP::OpenMP_CXX)
gnnav_set_warnings(gnnav_models)
