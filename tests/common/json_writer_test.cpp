// The JSON writer: numbers in their shortest round-trip form, and strings always valid UTF-8.
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "gnnav/common/json_writer.h"

namespace gnnav {
namespace {

std::string one(double d) {
  JsonWriter j(0);
  j.value(d);
  return j.str();
}

std::string one_float(float f) {
  JsonWriter j(0);
  j.value(f);
  return j.str();
}

TEST(JsonWriter, NumbersAreTheShortestTextThatReadsBackTheSame) {
  EXPECT_EQ(one(0.1), "0.1");
  EXPECT_EQ(one(0.9), "0.9");
  EXPECT_EQ(one(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(one(100.0), "100");
  EXPECT_EQ(one(-2.5e-12), "-2.5e-12");
  EXPECT_EQ(std::strtod(one(1.0 / 3).c_str(), nullptr), 1.0 / 3);
  // A float is printed as the float it is, not as the double it widens to.
  EXPECT_EQ(one_float(0.9f), "0.9");
  EXPECT_EQ(one(static_cast<double>(0.9f)), "0.8999999761581421");
  EXPECT_EQ(std::strtof(one_float(0.1f).c_str(), nullptr), 0.1f);
  EXPECT_EQ(one(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(one_float(std::numeric_limits<float>::infinity()), "null");
}

TEST(JsonWriter, FieldsKeepTheirOrderAndStringsStayValidUtf8) {
  JsonWriter j(0);
  j.begin_object().field("b", 1).field("a", 0.5f).field("s", std::string("x\xff\"y")).end_object();
  EXPECT_EQ(j.str(), "{\"b\":1,\"a\":0.5,\"s\":\"x\xef\xbf\xbd\\\"y\"}");
}

}  // namespace
}  // namespace gnnav
