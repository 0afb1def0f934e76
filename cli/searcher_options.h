#pragma once
// The searcher's options on the command line: every knob of runtime::SearcherOptions (the one
// owner), with the library's defaults, for each command that runs the searcher (`gnnav search`,
// `gnnav eval search`, `gnnav eval memory`).
#include <CLI/CLI.hpp>

#include <string>

#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/searcher.h"

namespace gnnav::cli {

// --max-steps, --look-cost, --prior-weight, --confirm-probability, --final-probability,
// --same-place, --success-distance, --view-margin, --camera-height.
void add_searcher_options(CLI::App& command, runtime::SearcherOptions& options);

// --room-vectors, --room-sharpness and --room-context: the prior's P(room | target) in a whole home.
void add_room_options(CLI::App& command, std::string& room_vectors, runtime::RoomPriorOptions& rooms);

// What a whole home takes unless the command line gives it (chosen on homes 1-20, docs/eval.md
// "Whole homes"): a budget of SearchBenchmarkOptions::kHomeMaxSteps, a prior weight of
// kHomePriorWeight, and the build's word vectors for the rooms. Call it from the callback.
void apply_home_defaults(const CLI::App& command, runtime::SearcherOptions& options, std::string& room_vectors);

}  // namespace gnnav::cli
