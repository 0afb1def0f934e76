#pragma once
// The part of `gnnav train --report` that other programs read back (gnnav pipeline's comparison
// table), as one struct shared by the writer (train_command.cpp) and every reader: write_fields()
// puts its keys into the report, from_json() reads them and throws gnnav::Error naming the file
// and the key when one is missing or not a number, so a changed writer cannot silently turn a
// reader's figures into zeros. The report's other keys (curve, config, timings) are for people.
#include <map>
#include <string>

#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::train {

struct SplitScores {
  double accuracy = 0, auc = 0, ap = 0;
  // PREFIXaccuracy, PREFIXauc, PREFIXap ("test_accuracy", ...).
  void write_fields(JsonWriter& j, const std::string& prefix) const;
  static SplitScores from_json(const JsonValue& v, const std::string& prefix, const std::string& file);
};

struct TrainReportSummary {
  int epochs_run = 0, best_epoch = 0;
  SplitScores val, test;                          // val_*, test_* (after calibration)
  std::map<std::string, SplitScores> heuristics;  // "heuristics": {name: {test_accuracy, test_auc, test_ap}}

  // Into an open JSON object: epochs_run, best_epoch, val_*, test_*, heuristics.
  void write_fields(JsonWriter& j) const;
  // Just the metrics (val_*, test_*, heuristics): the model file's gnnav_metrics.
  void write_metrics(JsonWriter& j) const;
  static TrainReportSummary from_json(const JsonValue& report, const std::string& file);
};

}  // namespace gnnav::train
