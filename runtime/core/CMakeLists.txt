# gnnav_runtime_core: the query core the robot links. It loads a model file, keeps the scene
# graph of known and detected objects, encodes it with the GAT of models/ and ranks the known
# objects for a target (search_session.h); it also holds the goal parser, the home's memory and
# the context pool. On gnnav::models (Eigen) only, never on train/ or dataset/.
gnnav_library(gnnav_runtime_core runtime_core
  src/context_pool.cpp
  src/goal_parser.cpp
  src/home_memory.cpp
  src/home_memory_file.cpp
  src/link_predictor.cpp
  src/mapped_file.cpp
  src/runtime_model.cpp
  src/scene_encoder.cpp
  src/scene_graph.cpp
  src/search_session.cpp)
target_link_libraries(gnnav_runtime_core PUBLIC gnnav::models)
