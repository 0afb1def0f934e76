#include "gnnav/eval/linkpred_report.h"

#include "gnnav/common/error.h"

namespace gnnav::eval {

void PairMetrics::write_fields(JsonWriter& j) const {
  j.field("accuracy", accuracy)
      .field("balanced_accuracy", balanced_accuracy)
      .field("auc", auc)
      .field("accuracy_balanced_sample", accuracy_balanced_sample)
      .field("pairs", pairs)
      .field("linked", linked);
}

PairMetrics PairMetrics::from_json(const JsonValue& v, const std::string& file) {
  PairMetrics m;
  m.accuracy = v.required_number("accuracy", file);
  m.balanced_accuracy = v.required_number("balanced_accuracy", file);
  m.auc = v.required_number("auc", file);
  m.accuracy_balanced_sample = v.required_number("accuracy_balanced_sample", file);
  m.pairs = static_cast<int64_t>(v.required_number("pairs", file));
  m.linked = static_cast<int64_t>(v.required_number("linked", file));
  return m;
}

void LinkPredThorSummary::to_json(JsonWriter& j) const {
  j.field("method", method);
  all.write_fields(j);
}

LinkPredThorSummary LinkPredThorSummary::from_json(std::string_view text, const std::string& file) {
  const JsonValue report = JsonValue::parse(text, file);
  const JsonValue& method = report.required("method", file);
  if (!method.is(JsonValue::Type::kString))
    throw Error(file + ": byte " + std::to_string(method.offset()) + ": \"method\" is not a string");
  return {method.string(), PairMetrics::from_json(report, file)};
}

}  // namespace gnnav::eval
