// The detector profile: COS-POMDP's table read with its room types, a profile without them, the
// fan-far fall-off, and a bad row named by file, line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gnnav/common/error.h"
#include "gnnav/runtime/detector_profile.h"

namespace gnnav::runtime {
namespace {

constexpr const char* kHeader = "scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\n";

TEST(DetectorProfile, ReadsTheTableAndNamesTheLineAndColumnOfABadRow) {
  const auto p =
      DetectorProfile::parse(std::string(kHeader) + "kitchen,Apple,29,20,0.592,40,40,326,0.109,1.783\n", "t.csv");
  EXPECT_NEAR(p.get("kitchen", "Apple").true_positive, 0.592, 1e-12);
  EXPECT_NEAR(p.get("kitchen", "Apple").false_positive, 0.109, 1e-12);
  EXPECT_NEAR(p.get("kitchen", "Apple").range_m, 1.783, 1e-12);
  EXPECT_EQ(p.get("bedroom", "Apple").true_positive, DetectorProfile::kDefault.true_positive);
  try {
    DetectorProfile::parse(std::string(kHeader) + "kitchen,Apple,29,20,1.5,40,40,326,0.109,1.783\n", "t.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv: line 2, column 5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TP_rate"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DetectorProfile::parse("a,b\n", "t.csv"), Error);
  EXPECT_THROW(DetectorProfile::parse("", "t.csv"), Error);
  try {
    DetectorProfile::parse(std::string(kHeader) + "kitchen,Apple\n", "t.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: expected 10"), std::string::npos) << e.what();
  }
}

TEST(DetectorProfile, ARowWithoutARoomTypeServesEveryRoom) {
  const auto p = DetectorProfile::parse("class,TP_rate,FP_rate,dist\r\nMug,0.5,0.2,2.5\r\n", "mine.csv");
  EXPECT_TRUE(p.has("kitchen", "Mug"));
  EXPECT_NEAR(p.get("bathroom", "Mug").false_positive, 0.2, 1e-12);
  EXPECT_FALSE(p.has("kitchen", "Knife"));
}

TEST(DetectorRates, FallOffBeyondTheRangeUnlessTheRangeIsHard) {
  DetectorRates r{0.8, 0.05, 2.0, false};
  EXPECT_DOUBLE_EQ(r.detection_probability(1.0), 0.8);
  EXPECT_NEAR(r.detection_probability(3.0), 0.8 * std::exp(-1.0), 1e-12);
  EXPECT_EQ(r.detection_probability(5.5), 0.0);
  EXPECT_DOUBLE_EQ(r.reach_m(), 5.0);
  r.hard_range = true;
  EXPECT_EQ(r.detection_probability(2.01), 0.0);
  EXPECT_DOUBLE_EQ(r.reach_m(), 2.0);
}

}  // namespace
}  // namespace gnnav::runtime
