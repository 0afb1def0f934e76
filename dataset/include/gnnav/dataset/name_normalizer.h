#pragma once
// The dataset stage normalises names with gnnav_names (shared with the runtime's label
// mapping); these are the names it uses, under the dataset namespace.
#include "gnnav/names/name_normalizer.h"

namespace gnnav::dataset {
using names::AliasTable;
using names::clean_text;
using names::NameNormalizer;
using names::NameNormalizerOptions;
using names::WordNet;
}  // namespace gnnav::dataset
