# gnnav_models: where training and the runtime meet. The model config, the parameter layout,
# the plain forward pass (written once, run by both), the safetensors model file and the word
# vectors. Depends on Eigen (and gnnav_common) only, so the robot can link it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
gnnav_library(gnnav_models models
  src/goal_model.cpp
  src/goal_vocabulary.cpp
  src/message_graph.cpp
  src/model_config.cpp
  src/model_file.cpp
  src/model_metadata.cpp
  src/ops.cpp
  src/pair_scores.cpp
  src/parameters.cpp
  src/safetensors.cpp
  src/support_head.cpp
  src/torch_layout.cpp
  src/word_vectors.cpp)
target_link_libraries(gnnav_models PUBLIC gnnav::common Eigen3::Eigen OpenMP::OpenMP_CXX)
# One Eigen memory layout for the library and everything that includes its headers. Eigen
# aligns to what the compiler's target allows (64 bytes with -march=native's AVX-512, 16
# without), and a matrix allocated inside the library but freed by a consumer built for
# another target corrupts the heap. Fixing the alignment makes the ABI the same on any CPU.
target_compile_definitions(gnnav_models PUBLIC EIGEN_MAX_ALIGN_BYTES=64)
