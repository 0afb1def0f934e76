// `gnnav prior`: the learned prior on its own, without a search (serve/prior_query.h): which of
// these receptacles does the target most likely rest on, with the share of each and the
// receptacles each share leaned on. One query from the options, or one per line of --file
// (JSON lines out; a bad line gets an error line and the rest go on).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/labelled_model.h"
#include "gnnav/serve/prior_query.h"

namespace gnnav::cli {
namespace {

struct PriorArgs {
  std::string model, vectors, target, receptacles, room, file;
  bool json = false, quiet = false;
};

struct Loaded {
  runtime::LabelledModel labelled;
  std::optional<runtime::RoomPrior> rooms;
  Loaded(const PriorArgs& a) : labelled(a.model, a.vectors) {
    if (labelled.vectors()) rooms.emplace(*labelled.vectors(), labelled.model().vocabulary());
  }
};

void print_table(const JsonValue& answer) {
  const JsonValue& t = answer.required("target", "answer");
  std::printf("target %s -> %s (%s%s%s)\n", t.required("label", "target").string().c_str(),
              t.required("category_name", "target").string().c_str(), t.required("mapping", "target").string().c_str(),
              t.required("rule", "target").string().empty() ? "" : ": ", t.required("rule", "target").string().c_str());
  std::printf("%6s  %-24s %-14s %-20s %s\n", "share", "receptacle", "room", "category", "leaned on");
  for (const JsonValue& r : answer.required("ranking", "answer").array()) {
    std::string because;
    for (const JsonValue& n : r.required("because", "ranking").array())
      because += (because.empty() ? "" : ", ") + n.required("receptacle", "because").string() + " " +
                 std::to_string(n.required_number("weight", "because")).substr(0, 4);
    std::printf("%5.1f%%  %-24s %-14s %-20s %s\n", 100 * r.required_number("share", "ranking"),
                r.required("receptacle", "ranking").string().c_str(), r.required("room", "ranking").string().c_str(),
                r.required("category_name", "ranking").string().c_str(), because.c_str());
  }
  for (const JsonValue& u : answer.required("unmapped", "answer").array())
    std::printf("(not ranked: %s maps onto no category)\n", u.string().c_str());
}

std::string answer_line(const Loaded& l, const serve::PriorQuery& q) {
  return serve::prior_answer_json(l.labelled.model(), l.labelled.mapper(), l.rooms ? &*l.rooms : nullptr, q);
}

// One answer per line of the file; a line that fails gets {"line": N, "error": "..."}.
void run_file(const Loaded& l, const PriorArgs& a) {
  std::ifstream in(a.file);
  if (!in) throw Error(a.file + ": cannot open");
  const auto start = std::chrono::steady_clock::now();
  int n = 0, failed = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const JsonValue q = JsonValue::parse(line, a.file + ": line " + std::to_string(n));
      std::printf("%s\n", answer_line(l, serve::parse_prior_query(q)).c_str());
    } catch (const Error& e) {
      ++failed;
      JsonWriter err(0);
      err.begin_object()
          .field("line", n)
          .field("error", a.file + ": line " + std::to_string(n) + ": " + e.what())
          .end_object();
      std::printf("%s\n", err.str().c_str());
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.quiet) std::fprintf(stderr, "prior: %d lines, %d errors, %.3f s\n", n, failed, s);
}

void run_prior(const PriorArgs& a) {
  if (a.file.empty() && (a.target.empty() || a.receptacles.empty()))
    throw Error("prior: give --target and --receptacles, or --file with one query per line");
  const Loaded l(a);
  if (!a.file.empty()) return run_file(l, a);
  const serve::PriorQuery q{a.target, serve::parse_receptacle_list(a.receptacles, a.room)};
  const std::string line = answer_line(l, q);
  if (a.json) return (void)std::printf("%s\n", line.c_str());
  print_table(JsonValue::parse(line, "answer"));
}

}  // namespace

void add_prior_command(CLI::App& app) {
  auto a = std::make_shared<PriorArgs>();
  auto* cmd = app.add_subcommand(
      "prior", "Rank receptacles for a target with the learned prior alone (shares, and what each leaned on)");
  cmd->add_option("--model", a->model, "The model (.safetensors)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--vectors", a->vectors,
                  "Word-vector cache: targets the vocabulary lacks by the vectors, and P(room | target) "
                  "(default: the build's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target", a->target, "The object to find (any English noun: \"stapler\", \"toy truck\")");
  cmd->add_option("--receptacles", a->receptacles, "Comma-separated receptacles, each optionally NAME@ROOM");
  cmd->add_option("--room", a->room, "The room of every receptacle that names none");
  cmd->add_option("--file", a->file,
                  "One JSON query per line ({\"target\", \"receptacles\", \"room\"}); JSON lines out")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", a->json, "The answer as JSON instead of a table");
  cmd->add_flag("-q,--quiet", a->quiet, "No summary line on stderr (--file)");
  cmd->callback([a] {
    if (a->vectors.empty()) a->vectors = default_word_vectors();
    run_prior(*a);
  });
}

}  // namespace gnnav::cli
