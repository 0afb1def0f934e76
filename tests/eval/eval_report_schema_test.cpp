// The eval report another program reads back (gnnav pipeline reads the linkpred-thor report's
// top level): what the writer writes, the reader's struct reads, and a report missing a key
// fails naming the file and the key instead of reading as zero.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/eval/linkpred_thor.h"

namespace gnnav::eval {
namespace {

LinkPredThorReport two_method_report() {
  LinkPredThorReport r;
  MethodResult gnn;
  gnn.name = "gnn";
  gnn.description = "the model";
  gnn.all = {0.9, 0.7, 0.8125, 0.675, 4950, 312};
  gnn.per_room["kitchen"] = {0.85, 0.6, 0.75, 0.625, 1225, 80};
  MethodResult no;
  no.name = "always_no";
  no.all = {0.93, 0.5, 0.5, 0.5, 4950, 312};
  r.methods = {gnn, no};
  r.categories = {"Apple", "CounterTop"};
  r.scenes = 120;
  return r;
}

// The summary's keys, one left out: the report a changed writer would produce.
std::string summary_without(const std::string& left_out) {
  const std::vector<std::pair<std::string, double>> numbers = {{"accuracy", 0.9}, {"balanced_accuracy", 0.7},
                                                               {"auc", 0.8125},   {"accuracy_balanced_sample", 0.675},
                                                               {"pairs", 4950},   {"linked", 312}};
  JsonWriter j;
  j.begin_object();
  if (left_out != "method") j.field("method", "gnn");
  for (const auto& [key, v] : numbers)
    if (key != left_out) j.field(key, v);
  j.field("scenes", 120).end_object();
  return j.str();
}

TEST(LinkPredThorSummary, ReadsBackTheFirstMethodOfTheWrittenReport) {
  const LinkPredThorSummary s = LinkPredThorSummary::from_json(linkpred_thor_json(two_method_report()), "r.json");
  EXPECT_EQ(s.method, "gnn");
  EXPECT_DOUBLE_EQ(s.all.accuracy, 0.9);
  EXPECT_DOUBLE_EQ(s.all.balanced_accuracy, 0.7);
  EXPECT_DOUBLE_EQ(s.all.auc, 0.8125);
  EXPECT_DOUBLE_EQ(s.all.accuracy_balanced_sample, 0.675);
  EXPECT_EQ(s.all.pairs, 4950);
  EXPECT_EQ(s.all.linked, 312);
}

TEST(LinkPredThorSummary, AMissingKeyFailsNamingTheFileAndTheKey) {
  EXPECT_NO_THROW(LinkPredThorSummary::from_json(summary_without(""), "runs/001/linkpred-thor.json"));
  for (const char* key :
       {"method", "accuracy", "balanced_accuracy", "auc", "accuracy_balanced_sample", "pairs", "linked"}) {
    try {
      LinkPredThorSummary::from_json(summary_without(key), "runs/001/linkpred-thor.json");
      ADD_FAILURE() << "no error without " << key;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("runs/001/linkpred-thor.json"), std::string::npos) << what;
      EXPECT_NE(what.find("missing key \"" + std::string(key) + "\""), std::string::npos) << what;
    }
  }
}

TEST(LinkPredThorSummary, AKeyOfTheWrongTypeFailsNamingIt) {
  try {
    LinkPredThorSummary::from_json(R"({"method": "gnn", "accuracy": "high"})", "lp.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lp.json: byte "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"accuracy\" is not a number"), std::string::npos) << e.what();
  }
  try {
    LinkPredThorSummary::from_json(R"({"method": 1})", "lp.json");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"method\" is not a string"), std::string::npos) << e.what();
  }
}

TEST(LinkPredThorSummary, TextThatIsNotJsonFailsNamingTheFile) {
  EXPECT_THROW(
      {
        try {
          LinkPredThorSummary::from_json("{\"method\": ", "lp.json");
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("lp.json"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
}

}  // namespace
}  // namespace gnnav::eval
