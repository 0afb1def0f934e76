#include "gnnav/common/utf8.h"

#include <gtest/gtest.h>

#include <string>

namespace gnnav {
namespace {

constexpr auto npos = std::string_view::npos;

TEST(Utf8, AcceptsEveryLengthAndTheLargestCodePoint) {
  EXPECT_EQ(first_invalid_utf8(""), npos);
  EXPECT_EQ(first_invalid_utf8("plain ascii\n"), npos);
  EXPECT_EQ(first_invalid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80 \xf4\x8f\xbf\xbf"), npos);
  EXPECT_EQ(first_invalid_utf8(std::string("a\0b", 3)), npos);  // NUL is a character
}

TEST(Utf8, NamesTheFirstBadByte) {
  EXPECT_EQ(first_invalid_utf8("ab\xe7"), 2u);                          // a lead byte cut off at the end
  EXPECT_EQ(first_invalid_utf8("ab\xe7\x9f"), 2u);                      // cut off after one continuation
  EXPECT_EQ(first_invalid_utf8("\x80"), 0u);                            // a continuation with no lead
  EXPECT_EQ(first_invalid_utf8("x\xc1\xbf"), 1u);                       // overlong, 2 bytes
  EXPECT_EQ(first_invalid_utf8("x\xe0\x9f\xbf"), 1u);                   // overlong, 3 bytes
  EXPECT_EQ(first_invalid_utf8("x\xf0\x8f\xbf\xbf"), 1u);               // overlong, 4 bytes
  EXPECT_EQ(first_invalid_utf8("xy\xed\xa0\x80"), 2u);                  // a surrogate
  EXPECT_EQ(first_invalid_utf8("\xf4\x90\x80\x80"), 0u);                // above U+10FFFF
  EXPECT_EQ(first_invalid_utf8("\xf5\x80\x80\x80"), 0u);                // no such lead byte
  EXPECT_EQ(first_invalid_utf8("ok \xc3\xa9 then \xe2\x28\xa1"), 11u);  // 3 + 2 + 6 bytes before it
}

}  // namespace
}  // namespace gnnav
