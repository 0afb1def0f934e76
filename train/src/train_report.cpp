#include "gnnav/train/train_report.h"

#include "gnnav/common/error.h"

namespace gnnav::train {

void SplitScores::write_fields(JsonWriter& j, const std::string& prefix) const {
  j.field(prefix + "accuracy", accuracy).field(prefix + "auc", auc).field(prefix + "ap", ap);
}

SplitScores SplitScores::from_json(const JsonValue& v, const std::string& prefix, const std::string& file) {
  return {v.required_number(prefix + "accuracy", file), v.required_number(prefix + "auc", file),
          v.required_number(prefix + "ap", file)};
}

void TrainReportSummary::write_metrics(JsonWriter& j) const {
  val.write_fields(j, "val_");
  test.write_fields(j, "test_");
  j.key("heuristics").begin_object();
  for (const auto& [name, h] : heuristics) {
    j.key(name).begin_object();
    h.write_fields(j, "test_");
    j.end_object();
  }
  j.end_object();
}

void TrainReportSummary::write_fields(JsonWriter& j) const {
  j.field("epochs_run", epochs_run).field("best_epoch", best_epoch);
  write_metrics(j);
}

TrainReportSummary TrainReportSummary::from_json(const JsonValue& report, const std::string& file) {
  TrainReportSummary s;
  s.epochs_run = static_cast<int>(report.required_number("epochs_run", file));
  s.best_epoch = static_cast<int>(report.required_number("best_epoch", file));
  s.val = SplitScores::from_json(report, "val_", file);
  s.test = SplitScores::from_json(report, "test_", file);
  const JsonValue& h = report.required("heuristics", file);
  if (!h.is(JsonValue::Type::kObject))
    throw Error(file + ": byte " + std::to_string(h.offset()) + ": \"heuristics\" is not an object");
  for (const auto& [name, m] : h.object())
    s.heuristics[name] = SplitScores::from_json(m, "test_", file + " (heuristics." + name + ")");
  return s;
}

}  // namespace gnnav::train
