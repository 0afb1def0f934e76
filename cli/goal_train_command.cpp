// `gnnav goal train`: the goal parser, trained on the SGL templates and the built-in cut
// templates (gnnav-learn; parsing with it is `gnnav goal`, in gnnav-sim).
//   gnnav goal train --templates sgl_templates.json --embeddings glove.gnnv --out goal.safetensors
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/eval/goal_benchmark.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/train/goal_trainer.h"

namespace gnnav::cli {
namespace {

struct GoalTrainArgs {
  std::string embeddings, out, report, robustness;
  train::GoalSources sources;
  train::GoalDataOptions data;
  train::GoalTrainOptions train;
  bool quiet = false;
};

// A wording no template has (synonyms, word order, politeness, implicit requests): measured,
// never trained on.
struct Probe {
  std::string text, expected, got;
};

std::vector<Probe> robustness_probes(const std::string& robustness, const models::GoalModelFile& model,
                                     const models::WordVectors& vectors) {
  std::vector<Probe> probes;
  if (robustness.empty()) return probes;
  const std::string blob = models::serialize_goal_model(model);
  runtime::GoalParser parser = runtime::GoalParser::from_bytes(blob, "the new model", &vectors);
  for (const auto& c : eval::read_goal_cases(robustness))
    probes.push_back({c.text, c.goal(), parser.parse(c.text).sgl()});
  return probes;
}

void write_goal_report(const std::string& path, const train::GoalDataset& data, const train::GoalTrainResult& r,
                       const std::vector<Probe>& probes, int right) {
  JsonWriter j;
  j.begin_object().field("templates", data.templates).field("held_out_templates", data.held_out_templates);
  j.field("train_sentences", static_cast<int64_t>(data.train.size())).field("phrasing_sentences", data.phrasings);
  j.field("test_sentences", static_cast<int64_t>(data.test.size()));
  for (const auto& [name, acc] : {std::pair{"train", &r.train}, std::pair{"test_held_out_templates", &r.test}}) {
    j.key(name).begin_object();
    for (size_t k = 0; k < models::kGoalSlots; ++k) j.field(models::goal_slot_names()[k], acc->slot[k]);
    j.field("goal", acc->goal).end_object();
  }
  j.key("robustness")
      .begin_object()
      .field("right", right)
      .field("total", static_cast<int64_t>(probes.size()))
      .key("cases")
      .begin_array();
  for (const auto& p : probes)
    j.begin_object().field("instruction", p.text).field("expected", p.expected).field("got", p.got).end_object();
  j.end_array().end_object().field("final_loss", r.final_loss).field("seconds", r.seconds).end_object();
  write_file_atomically(path, j.str() + "\n");
}

void print_goal_summary(const GoalTrainArgs& a, const train::GoalDataset& data, const train::GoalTrainResult& r,
                        const std::vector<Probe>& probes, int right) {
  std::printf(
      "goal parser: %d templates (%d held out), %zu training sentences (%d from the phrasing grammar) and %zu test "
      "sentences, %.1f s\n",
      data.templates, data.held_out_templates, data.train.size(), data.phrasings, data.test.size(), r.seconds);
  std::printf("held-out templates: action %.2f%%  object %.2f%%  subject %.2f%%  whole goal %.2f%%\n",
              100 * r.test.slot[0], 100 * r.test.slot[1], 100 * r.test.slot[2], 100 * r.test.goal);
  if (!probes.empty()) {
    std::printf("wording no template has: %d of %zu right\n", right, probes.size());
    for (const auto& p : probes)
      if (p.got != p.expected)
        std::printf("  %-50s expected %-28s got %s\n", p.text.c_str(), p.expected.c_str(), p.got.c_str());
  }
  std::printf("wrote %s\n", a.out.c_str());
}

void run_goal_train(GoalTrainArgs a) {
  const models::WordVectors vectors = models::WordVectors::load(a.embeddings);
  const auto data = train::make_goal_dataset(a.sources, a.data);
  a.train.progress = !a.quiet;
  auto r = train::train_goal_parser(data, vectors, a.train);
  const std::vector<Probe> probes = robustness_probes(a.robustness, r.model, vectors);
  r.model.metadata["gnnav_goal_test_accuracy"] = std::to_string(r.test.goal);
  // What it learned from: `gnnav goal` warns when a parser knows the cut task only.
  r.model.metadata["gnnav_goal_tasks"] = a.sources.sgl_templates.empty() && a.data.phrasings_per_task == 0
                                             ? "cut"
                                             : "picknplace,object_delivery,cook,clean,cut";
  write_file_atomically(a.out, models::serialize_goal_model(r.model));
  int right = 0;
  for (const auto& p : probes) right += p.got == p.expected;
  if (!a.report.empty()) write_goal_report(a.report, data, r, probes, right);
  if (!a.quiet) print_goal_summary(a, data, r, probes, right);
}

}  // namespace

void add_goal_train_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("goal", std::string(summary_of("goal", "train")));
  cmd->require_subcommand(1);
  auto t = std::make_shared<GoalTrainArgs>();
  auto* tr =
      cmd->add_subcommand("train", "Train the goal parser on the SGL templates (and the built-in cut templates)");
  tr->add_option("--templates", t->sources.sgl_templates,
                 "sgl_templates.json (without it: the built-in cut templates and the phrasing grammar)")
      ->check(CLI::ExistingFile);
  tr->add_option("--cut-templates", t->sources.cut_templates,
                 "Cut templates in the same layout (default: the built-in ones)")
      ->check(CLI::ExistingFile);
  tr->add_option("--phrasings", t->sources.phrasings,
                 "The phrasing grammar (default: the built-in train/data/goal_phrasings.json)")
      ->check(CLI::ExistingFile);
  tr->add_option("--lexicon", t->sources.lexicon,
                 "Everyday words for types, word<TAB>type (default: the built-in train/data/goal_lexicon.tsv)")
      ->check(CLI::ExistingFile);
  tr->add_option("--defaults", t->sources.defaults,
                 "Household default subjects (default: the built-in train/data/goal_subject_defaults.tsv)")
      ->check(CLI::ExistingFile);
  tr->add_option("--types", t->sources.object_types,
                 "AI2-THOR's object_types.csv: every type and its kinds (default: built-in lists)")
      ->check(CLI::ExistingFile);
  tr->add_option("--phrasings-per-task", t->data.phrasings_per_task,
                 "Sentences from the phrasing grammar per task (0: none)")
      ->capture_default_str();
  tr->add_option("--embeddings", t->embeddings, "The GloVe cache (gnnav embeddings import)")
      ->required()
      ->check(CLI::ExistingFile);
  tr->add_option("--out", t->out, "The model file to write")->required();
  tr->add_option("--report", t->report, "Write accuracies (held-out templates, robustness) as JSON here");
  tr->add_option("--robustness", t->robustness, "TSV of instruction, action, object, subject: wording no template has")
      ->check(CLI::ExistingFile);
  tr->add_option("--steps", t->train.steps, "Optimiser steps")->capture_default_str();
  tr->add_option("--ema", t->train.ema_decay,
                 "Keep an exponential moving average of the weights with this decay (0: off)")
      ->capture_default_str();
  tr->add_option("--members", t->train.members,
                 "Train this many parsers, from seeds SEED, SEED+1, ..., into one file that averages their predictions")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  tr->add_option("--seed", t->train.seed, "Seed")->capture_default_str();
  tr->add_option("--threads", t->train.threads, "OpenMP/Eigen threads (same seed and threads: bit-identical weights)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  tr->add_flag("-q,--quiet", t->quiet, "No progress or summary");
  tr->callback([t] { run_goal_train(*t); });
}

}  // namespace gnnav::cli
