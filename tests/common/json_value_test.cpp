// JsonValue's strings: every escape of JSON's table, \u escapes with surrogate pairs, and the
// errors that name the file and the byte.
#include "gnnav/common/json_value.h"

#include <gtest/gtest.h>

#include <string>

#include "gnnav/common/error.h"

namespace {

using gnnav::JsonValue;

std::string parsed_string(const std::string& text) { return JsonValue::parse(text, "t.json").string(); }

std::string error_of(const std::string& text) {
  try {
    JsonValue::parse(text, "t.json");
  } catch (const gnnav::Error& e) {
    return e.what();
  }
  return "";
}

TEST(JsonValueString, DecodesEveryEscapeOfTheTable) {
  EXPECT_EQ(parsed_string(R"("a\"b\\c\/d\be\ff\ng\rh\ti")"), "a\"b\\c/d\be\ff\ng\rh\ti");
}

TEST(JsonValueString, DecodesUnicodeEscapesAndSurrogatePairs) {
  EXPECT_EQ(parsed_string(R"("caf\u00e9")"), "caf\xc3\xa9");
  EXPECT_EQ(parsed_string(R"("\ud83d\ude00")"), "\xf0\x9f\x98\x80");
  EXPECT_EQ(parsed_string("\"cr\xc3\xa8me\""), "cr\xc3\xa8me");  // UTF-8 copied as it is
}

TEST(JsonValueString, RefusesBadEscapesNamingTheFileAndByte) {
  for (const char* bad :
       {R"("a\x")", R"("\ud83d")", R"("\ude00")", R"("\ud83d\u0041")", "\"\\", "\"a\x01\"", "\"\xff\""}) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find("t.json"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("byte"), std::string::npos) << bad << ": " << e;
  }
  EXPECT_NE(error_of(R"("a\x")").find("bad escape"), std::string::npos);
  EXPECT_NE(error_of(R"("\ud83d")").find("lone surrogate"), std::string::npos);
  EXPECT_NE(error_of("\"\xff\"").find("invalid UTF-8"), std::string::npos);
}

}  // namespace
