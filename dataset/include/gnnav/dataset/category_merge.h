#pragma once
// Categories that name the same thing, merged into one (`gnnav graph --merge-same-things`). Two
// sources spell things differently: the AI2-THOR class table says "countertop" and "fridge",
// VG150 says "counter" and, elsewhere, "refrigerator". Through WordNet (names/vocabulary_match.h,
// each name standing for one sense), two categories are the same thing when
//   - their senses are one synset (fridge, refrigerator), or
//   - one's sense is a kind of surface and the other's is the whole it is the surface of
//     (countertop, counter; tabletop, table): what rests on one rests on the other.
// Kinds are not merged: a desk is a kind of table, but a separate piece of furniture. The merged
// category keeps the spelling that was named first (sources are read in the order given, so the
// first source's vocabulary, e.g. the robot's class list, names the result).
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "gnnav/names/name_normalizer.h"

namespace gnnav::dataset {

// A name -> WordNet sense map: VG's object_synsets.json ("table": "table.n.02"). Throws
// gnnav::Error naming the file when it is not a JSON object of strings.
std::unordered_map<std::string, std::string> read_object_synsets(const std::string& path);

// For each of `names` (canonical category names, in the order they were first named), the index
// of the name it merges into: itself, or an earlier name of the same thing. `senses`, when given,
// says which sense a name stands for (VG's object_synsets.json: "paper" is paper.n.01, the
// material, not the newspaper); other names take their first physical-object sense.
std::vector<uint32_t> same_thing_merges(const std::vector<std::string>& names, const names::NameNormalizer& normalizer,
                                        const std::unordered_map<std::string, std::string>* senses = nullptr);

}  // namespace gnnav::dataset
