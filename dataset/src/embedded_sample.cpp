// The household sample compiled into the library (see cmake/GnnavEmbedFile.cmake), so that
// `gnnav graph` with no input has data without looking for files.
#include <cstddef>
#include <string_view>

#include "gnnav/dataset/graph_builder.h"

std::string_view gnnav_household_relationships();
std::string_view gnnav_household_aliases();
std::string_view gnnav_vg150_spatial_counts();

namespace gnnav::dataset {

std::string_view embedded_sample_json() { return gnnav_household_relationships(); }

std::string_view embedded_sample_aliases() { return gnnav_household_aliases(); }

std::string_view embedded_vg150_spatial_counts() { return gnnav_vg150_spatial_counts(); }

}  // namespace gnnav::dataset
