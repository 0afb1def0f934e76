#include "searcher_options.h"

#include <cstdio>

#include "commands.h"
#include "gnnav/eval/search_benchmark.h"

namespace gnnav::cli {
namespace {

// A number option within [lo, hi], its default shown in --help.
void ranged(CLI::App& c, const char* name, double& value, double lo, double hi, const std::string& help) {
  c.add_option(name, value, help)->check(CLI::Range(lo, hi))->capture_default_str();
}

}  // namespace

void add_searcher_options(CLI::App& c, runtime::SearcherOptions& o) {
  c.add_option("--max-steps", o.max_steps, "The budget: primitive actions per search, Done included")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c.add_option("--look-cost", o.look_cost,
               "Actions a look at an area costs beyond the drive: the next look maximises "
               "share^w * gain / (drive + this)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ranged(c, "--prior-weight", o.prior_weight, 0.0, 10.0,
         "w: how much the prior's shares count against the drive (0: not at all, the nearest unseen area)");
  ranged(c, "--surface-weight", o.surface_weight, 0.0, 2.0,
         "b: an area's share also grows as (its surface points)^b (0: per piece of furniture, 1: per unit of "
         "surface)");
  ranged(c, "--confirm-probability", o.confirm_probability, 0.5, 0.999999,
         "Done once P(the target is at the sighting) reaches this, from the detector's rates");
  ranged(c, "--final-probability", o.final_probability, 0.0, 1.0, "The same on the budget's last action");
  ranged(c, "--same-place", o.same_place_m, 0.05, 5.0, "Detections this close (metres) are one sighting");
  ranged(c, "--success-distance", o.success_distance_m, 0.1, 10.0,
         "Done needs the target in view at most this far (metres)");
  ranged(c, "--view-margin", o.map.view_margin_m, 0.0, 10.0,
         "Viewpoints up to the detector's range plus this (metres)");
  c.add_option("--camera-height", o.map.camera_height_m, "Furniture taller than this (metres) blocks sight")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void add_room_options(CLI::App& c, std::string& room_vectors, runtime::RoomPriorOptions& rooms) {
  c.add_option("--room-vectors", room_vectors,
               "In a home: word vectors for the prior's P(room | target) (default: the build's cache, "
               "GNNAV_EMBEDDINGS; without any the rooms are not weighed)")
      ->check(CLI::ExistingFile);
  ranged(c, "--room-sharpness", rooms.sharpness, 0.0, 1000.0,
         "In a home: k in P(room | target) ~ exp(k * how much nearer the target's word vector is to the room's "
         "name than the vocabulary's)");
  ranged(c, "--room-context", rooms.context_weight, 0.0, 100.0,
         "In a home: how much a room's furniture counts beside its name in the room's word vector");
}

void apply_home_defaults(const CLI::App& c, runtime::SearcherOptions& o, std::string& room_vectors) {
  if (c.count("--max-steps") == 0) o.max_steps = eval::SearchBenchmarkOptions::kHomeMaxSteps;
  if (c.count("--prior-weight") == 0) o.prior_weight = eval::SearchBenchmarkOptions::kHomePriorWeight;
  if (room_vectors.empty()) room_vectors = default_word_vectors();
  if (room_vectors.empty())
    std::fprintf(stderr,
                 "gnnav: note: no word vectors (run scripts/setup.sh or give --room-vectors): the prior "
                 "does not weigh the rooms\n");
}

}  // namespace gnnav::cli
