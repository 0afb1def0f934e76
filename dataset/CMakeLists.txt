# gnnav_dataset: Visual Genome relationships (and pre-counted tables) to the co-occurrence graph.
find_package(simdjson REQUIRED)
find_package(ZLIB REQUIRED)
# Debian 12's libzip CMake config demands the zip command-line tools; pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/household_relationships.cpp gnnav_household_relationships
                 ${CMAKE_CURRENT_SOURCE_DIR}/sample/household_relationships.json)
gnnav_embed_file(${_gen}/household_aliases.cpp gnnav_household_aliases
                 ${CMAKE_CURRENT_SOURCE_DIR}/sample/household_aliases.txt)
# Real Visual Genome facts for the embedded default: spatial triplet counts derived from the VG150
# train split (dataset/sample/make_vg150_spatial.py; Visual Genome, CC BY 4.0).
gnnav_embed_file(${_gen}/vg150_spatial_counts.cpp gnnav_vg150_spatial_counts
                 ${CMAKE_CURRENT_SOURCE_DIR}/sample/vg150_spatial_counts.tsv)

gnnav_library(gnnav_dataset dataset
  src/byte_source.cpp
  src/category_merge.cpp
  src/cooccurrence_graph.cpp
  src/count_table_reader.cpp
  src/embedded_sample.cpp
  src/graph_builder.cpp
  src/graph_file.cpp
  src/graph_summary.cpp
  src/json_array_splitter.cpp
  src/link_split.cpp
  src/ondemand_image_reader.cpp
  src/predicates.cpp
  src/raw_forms.cpp
  src/string_interner.cpp
  src/image_queue.cpp
  src/vg_reader.cpp
  ${_gen}/household_relationships.cpp
  ${_gen}/household_aliases.cpp
  ${_gen}/vg150_spatial_counts.cpp)
target_link_libraries(gnnav_dataset
  PUBLIC gnnav::common gnnav::names
  PRIVATE simdjson::simdjson ZLIB::ZLIB PkgConfig::LIBZIP)

# simdjson's On-Demand API is header-only: its parsing code compiles for this library's
# instruction set, and simdjson takes its Haswell (AVX2) kernels only when PCLMULQDQ is enabled
# as well. x86-64-v3 leaves PCLMULQDQ out, though every AVX2 CPU has it (Haswell, Zen), so without
# this flag the VG reader ran simdjson's scalar fallback (simdjson::fallback::ondemand in a
# profile). ondemand_image_reader.cpp refuses to compile if it would run the fallback on AVX2.
if(NOT GNNAV_NATIVE AND GNNAV_ARCH MATCHES "^x86-64-v[234]$")
  target_compile_options(gnnav_dataset PRIVATE -mpclmul)
endif()
