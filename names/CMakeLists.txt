# gnnav_names: category-name normalisation shared by the dataset stage and the runtime's label
# mapping (ICU for Unicode lower-casing and NFKC; WordNet's dictionary files for singulars).
find_package(ICU REQUIRED COMPONENTS uc)
add_library(gnnav_names src/name_normalizer.cpp)
add_library(gnnav::names ALIAS gnnav_names)
target_include_directories(gnnav_names PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gnnav_names PUBLIC gnnav::common PRIVATE ICU::uc)
gnnav_set_warnings(gnnav_names)
