# gnnav_train: what only training needs. The backward halves of the ops, the autodiff tape,
# Adam, negative sampling, metrics, Platt calibration (Ceres), the classic heuristics (Katz
# with CHOLMOD), the training-curve PNG (OpenCV), and the word-vector importer (simdjson).
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(simdjson REQUIRED)
# Debian 12's SuiteSparse ships no CMake config or pkg-config file for CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/cut_templates.cpp gnnav_cut_templates ${CMAKE_CURRENT_SOURCE_DIR}/data/cut_templates.json)
gnnav_embed_file(${_gen}/goal_phrasings.cpp gnnav_goal_phrasings ${CMAKE_CURRENT_SOURCE_DIR}/data/goal_phrasings.json)
gnnav_embed_file(${_gen}/goal_lexicon.cpp gnnav_goal_lexicon ${CMAKE_CURRENT_SOURCE_DIR}/data/goal_lexicon.tsv)
gnnav_embed_file(${_gen}/goal_defaults.cpp gnnav_goal_defaults ${CMAKE_CURRENT_SOURCE_DIR}/data/goal_subject_defaults.tsv)
gnnav_library(gnnav_train train
  ${_gen}/cut_templates.cpp
  ${_gen}/goal_phrasings.cpp
  ${_gen}/goal_lexicon.cpp
  ${_gen}/goal_defaults.cpp
  src/checkpoint.cpp
  src/goal_data.cpp
  src/goal_trainer.cpp
  src/heuristics.cpp
  src/metrics.cpp
  src/ops_backward.cpp
  src/parameter_init.cpp
  src/platt.cpp
  src/support_targets.cpp
  src/trainer.cpp
  src/training_curve.cpp
  src/word_vector_import.cpp)
# The sources that bring Ceres (and with it glog, gflags, CHOLMOD) stay units of their own, out
# of the unity build's batches: a program that links gnnav_train for something else (gnnav-sim)
# then never pulls their objects in, and --as-needed leaves those libraries off its load list.
set_source_files_properties(src/platt.cpp src/heuristics.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(gnnav_train
  PUBLIC gnnav::models gnnav::dataset
  PRIVATE Ceres::ceres ${OpenCV_LIBS} simdjson::simdjson ${CHOLMOD_LIBRARY})
target_include_directories(gnnav_train SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
