#pragma once
// The link-prediction report's figures and the part of it that programs read back, in a library
// of their own (gnnav_eval_reports, on gnnav::common alone) so that a reader such as `gnnav
// pipeline` shares the writer's schema without linking the evaluation.
#include <cstdint>
#include <string>
#include <string_view>

#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::eval {

struct PairMetrics {
  double accuracy = 0, balanced_accuracy = 0, auc = 0, accuracy_balanced_sample = 0;
  int64_t pairs = 0, linked = 0;
  // Its keys (accuracy, ..., pairs, linked) into an open JSON object, and back: from_json throws
  // gnnav::Error naming `file` and the key when one is missing or not a number.
  void write_fields(JsonWriter& j) const;
  static PairMetrics from_json(const JsonValue& v, const std::string& file);
};

// The part of the report that programs read back (gnnav pipeline's THOR columns): the first
// method's (gnn's) name and metrics over all pairs, at the report's top level. One struct for the
// writer (linkpred_thor_json) and every reader, so a changed writer cannot silently turn a
// reader's figures into zeros; the report's other keys are for people and Python.
struct LinkPredThorSummary {
  std::string method;
  PairMetrics all;
  void to_json(JsonWriter& j) const;  // into the report's open top-level object
  // The report's text; throws gnnav::Error("FILE: byte N: missing key \"KEY\"", or not a number).
  static LinkPredThorSummary from_json(std::string_view text, const std::string& file);
};

}  // namespace gnnav::eval
