# gnnav_models: where training and the runtime meet. The model config, the parameter layout,
# the plain forward pass (written once, run by both), the safetensors model file and the word
# vectors. Depends on Eigen (and gnnav_common) only, so the robot can link it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
gnnav_library(gnnav_models models
  src/json_value.cpp
  src/message_graph.cpp
  src/model_config.cpp
  src/model_file.cpp
  src/ops.cpp
  src/parameters.cpp
  src/safetensors.cpp
  src/word_vectors.cpp)
target_link_libraries(gnnav_models PUBLIC gnnav::common Eigen3::Eigen OpenMP::OpenMP_CXX)
