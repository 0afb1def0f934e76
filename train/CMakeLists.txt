# gnnav_train: what only training needs. The backward halves of the ops, the autodiff tape,
# Adam, negative sampling, the training-curve PNG (OpenCV), and the word-vector importer
# (simdjson); the scores it validates and calibrates with are gnnav::scoring.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(simdjson REQUIRED)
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
  src/link_loss.cpp
  src/ops_backward.cpp
  src/parameter_init.cpp
  src/slowdown_watch.cpp
  src/support_head_backward.cpp
  src/support_targets.cpp
  src/trainer.cpp
  src/training_curve.cpp
  src/word_vector_import.cpp)
target_link_libraries(gnnav_train
  PUBLIC gnnav::models gnnav::dataset gnnav::scoring
  PRIVATE gnnav::runtime_tasks ${OpenCV_LIBS} simdjson::simdjson)  # runtime_tasks: the household types

# The part of `gnnav train --report` other programs read back (train_report.h): on
# gnnav::common alone, so `gnnav pipeline` reads a training's figures without the trainer.
gnnav_library(gnnav_train_report train_report STATIC src/train_report.cpp)
target_link_libraries(gnnav_train_report PUBLIC gnnav::common)
