# gnnav::runtime_labels: detector labels to model categories (normalisation shared with the
# dataset stage through gnnav_names, aliases, GloVe nearest-category fallback).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/ai2thor_type_aliases.cpp gnnav_ai2thor_type_aliases
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/ai2thor_type_aliases.txt)
gnnav_library(gnnav_runtime_labels runtime_labels src/label_mapper.cpp ${_gen}/ai2thor_type_aliases.cpp)
target_link_libraries(gnnav_runtime_labels PUBLIC gnnav::runtime_core gnnav::names)
