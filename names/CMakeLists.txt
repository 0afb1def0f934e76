# gnnav_names: category-name normalisation shared by the dataset stage and the runtime's label
# mapping (ICU for Unicode lower-casing and NFKC; WordNet's dictionary files for singulars).
find_package(ICU REQUIRED COMPONENTS uc)
gnnav_library(gnnav_names names src/name_normalizer.cpp src/wordnet_synsets.cpp src/vocabulary_match.cpp
              src/named_holder.cpp)
target_link_libraries(gnnav_names PUBLIC gnnav::common PRIVATE ICU::uc)
