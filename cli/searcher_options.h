#pragma once
// The searcher's options on the command line: every knob of runtime::SearcherOptions (the one
// owner), with the library's defaults, for each command that runs the searcher (`gnnav search`,
// `gnnav eval search`, `gnnav eval memory`).
#include <CLI/CLI.hpp>

#include "gnnav/runtime/searcher.h"

namespace gnnav::cli {

// --max-steps, --look-cost, --prior-weight, --confirm-probability, --final-probability,
// --same-place, --success-distance, --view-margin, --camera-height.
void add_searcher_options(CLI::App& command, runtime::SearcherOptions& options);

}  // namespace gnnav::cli
