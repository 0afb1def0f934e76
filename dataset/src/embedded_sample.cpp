// The household sample compiled into the library (see cmake/GnnavEmbedFile.cmake), so that
// `gnnav graph` with no input has data without looking for files.
#include <cstddef>
#include <string_view>

#include "gnnav/dataset/graph_builder.h"

extern const unsigned char gnnav_household_relationships[];
extern const std::size_t gnnav_household_relationships_size;
extern const unsigned char gnnav_household_aliases[];
extern const std::size_t gnnav_household_aliases_size;
extern const unsigned char gnnav_vg150_spatial_counts[];
extern const std::size_t gnnav_vg150_spatial_counts_size;

namespace gnnav::dataset {

std::string_view embedded_sample_json() {
  return {reinterpret_cast<const char*>(gnnav_household_relationships), gnnav_household_relationships_size};
}

std::string_view embedded_sample_aliases() {
  return {reinterpret_cast<const char*>(gnnav_household_aliases), gnnav_household_aliases_size};
}

std::string_view embedded_vg150_spatial_counts() {
  return {reinterpret_cast<const char*>(gnnav_vg150_spatial_counts), gnnav_vg150_spatial_counts_size};
}

}  // namespace gnnav::dataset
