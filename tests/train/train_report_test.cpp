// The train report's schema (train/train_report.h): what the writer puts in, the readers get back,
// and a report that lacks a key fails its reader with the file and the key named.
#include "gnnav/train/train_report.h"

#include <gtest/gtest.h>

#include <string>

#include "gnnav/common/error.h"

namespace gnnav::train {
namespace {

TrainReportSummary example() {
  TrainReportSummary s;
  s.epochs_run = 312, s.best_epoch = 160;
  s.val = {0.91, 0.95, 0.94};
  s.test = {0.88, 0.93, 0.92};
  s.heuristics["adamic_adar"] = {0.71, 0.80, 0.78};
  s.heuristics["katz"] = {0.73, 0.82, 0.79};
  return s;
}

std::string report_text(const TrainReportSummary& s) {
  JsonWriter j;
  j.begin_object().field("model", "m.safetensors");
  s.write_fields(j);
  j.end_object();
  return j.str();
}

std::string error_of(const std::string& text) {
  try {
    TrainReportSummary::from_json(JsonValue::parse(text, "run/report.json"), "run/report.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TrainReport, WhatTheWriterPutsInTheReaderGetsBack) {
  const TrainReportSummary s = example();
  const TrainReportSummary r = TrainReportSummary::from_json(JsonValue::parse(report_text(s), "r.json"), "r.json");
  EXPECT_EQ(r.epochs_run, 312);
  EXPECT_EQ(r.best_epoch, 160);
  EXPECT_DOUBLE_EQ(r.val.auc, 0.95);
  EXPECT_DOUBLE_EQ(r.test.ap, 0.92);
  ASSERT_EQ(r.heuristics.size(), 2u);
  EXPECT_DOUBLE_EQ(r.heuristics.at("katz").auc, 0.82);
}

TEST(TrainReport, AMissingKeyNamesTheFileAndTheKey) {
  std::string text = report_text(example());
  const size_t at = text.find("\"test_auc\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "\"test_AUC\"");  // the key the reader needs is gone
  const std::string e = error_of(text);
  EXPECT_NE(e.find("run/report.json"), std::string::npos) << e;
  EXPECT_NE(e.find("missing key \"test_auc\""), std::string::npos) << e;
}

TEST(TrainReport, AHeuristicWithoutItsAucNamesWhichOne) {
  std::string text = report_text(example());
  const size_t katz = text.find("\"katz\"");
  const size_t at = text.find("\"test_auc\"", katz);
  text.replace(at, 10, "\"tset_auc\"");
  EXPECT_NE(error_of(text).find("heuristics.katz"), std::string::npos) << error_of(text);
}

TEST(TrainReport, AValueOfAnotherTypeIsRefused) {
  std::string text = report_text(example());
  const size_t at = text.find("\"epochs_run\"");
  text.replace(at, std::string("\"epochs_run\": 312").size(), "\"epochs_run\": \"312\"");
  EXPECT_NE(error_of(text).find("\"epochs_run\" is not a number"), std::string::npos) << error_of(text);
}

}  // namespace
}  // namespace gnnav::train
