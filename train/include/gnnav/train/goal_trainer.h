#pragma once
// Training data and training for the goal parser (models/goal_model.h).
//
// Data. Instructions are generated from the Symbolic Goal Learning templates
// (sgl_templates.json: picknplace, object_delivery, cook, clean) and the project's own cut
// templates (train/data/cut_templates.json), filled with AI2-THOR object names of the right
// kinds (pickupable objects, receptacles, cookable, cleanable and sliceable ones), written as
// words ("butter knife") and labelled as single lower-case words ("butterknife"). Goals:
//   picknplace       contain <obj1> <obj2>
//   object_delivery  contain <obj> hand
//   cook             cook <obj2> <appliance> (the appliance only if the template names it, else unknown)
//   clean            clean <obj2> sink (cleaning happens at the sink)
//   cut              cut <obj1> knife (the knife is the only cutting tool)
// A template without an object slot has object "unknown". Whole templates are held out for the
// test set: in every (task, variant) group, every fifth template.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "gnnav/models/goal_model.h"
#include "gnnav/models/word_vectors.h"

namespace gnnav::train {

struct GoalExample {
  std::string text;
  std::array<std::string, models::kGoalSlots> goal;  // action, object, subject
  std::string group;                                 // "cook/complete/Microwave", ...
};

struct GoalDataOptions {
  int fillings_per_template = 40;       // training sentences per template (distinct fillings)
  int test_fillings_per_template = 20;  // test sentences per held-out template
  int hold_out_every = 5;               // every n-th template of a group is held out
  uint64_t seed = 0;
};

struct GoalDataset {
  std::vector<GoalExample> train, test;
  std::array<std::vector<std::string>, models::kGoalSlots> classes;
  int templates = 0, held_out_templates = 0;
};

// Throws gnnav::Error naming the file and position for malformed template files.
GoalDataset make_goal_dataset(const std::filesystem::path& sgl_templates, const std::filesystem::path& cut_templates,
                              const GoalDataOptions& options = {});
// The built-in cut templates (train/data/cut_templates.json, embedded).
std::string_view builtin_cut_templates();

struct GoalTrainOptions {
  int steps = 3000, batch = 64;
  double lr = 0.003;
  uint64_t seed = 0;
  bool progress = true;
};

struct SlotAccuracy {
  std::array<double, models::kGoalSlots> slot{};  // per slot
  double goal = 0;                                // all three right
  int examples = 0;
};

struct GoalTrainResult {
  models::GoalModelFile model;
  SlotAccuracy train, test;
  double final_loss = 0, seconds = 0;
};

// The token table the model carries: every word of the training sentences and the class names,
// with its GloVe row (zero if GloVe lacks it).
GoalTrainResult train_goal_parser(const GoalDataset& data, const models::WordVectors& vectors, const GoalTrainOptions& options = {});

}  // namespace gnnav::train
