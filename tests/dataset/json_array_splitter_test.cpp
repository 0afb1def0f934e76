#include "gnnav/dataset/json_array_splitter.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gnnav/common/random.h"

namespace gnnav::dataset {
namespace {

struct Piece {
  uint64_t begin, end;
  bool at_close;
  bool operator==(const Piece&) const = default;
};

// Feeds `text` in chunks of the given sizes (cycled) and collects the element ranges.
std::vector<Piece> split(const std::string& text, const std::vector<size_t>& chunks) {
  JsonArraySplitter s;
  std::vector<Piece> out;
  size_t pos = 0, k = 0;
  while (pos < text.size()) {
    size_t n = std::min(chunks[k++ % chunks.size()], text.size() - pos);
    s.scan(text.data() + pos, n, pos, [&](uint64_t b, uint64_t e, bool c) { out.push_back({b, e, c}); });
    pos += n;
  }
  s.finish(text.size());
  return out;
}

std::vector<std::string> elements(const std::string& text, const std::vector<size_t>& chunks) {
  std::vector<std::string> out;
  for (const auto& p : split(text, chunks)) out.push_back(text.substr(p.begin, p.end - p.begin));
  return out;
}

TEST(JsonArraySplitter, SplitsTopLevelElementsOnly) {
  const std::string text = R"( [ {"a": [1, 2, {"b": "x,]y"}]}, "s,t", 3 ,{"q": "\"],["}] )";
  const std::vector<std::string> want = {R"( {"a": [1, 2, {"b": "x,]y"}]})", R"( "s,t")", " 3 ", R"({"q": "\"],["})"};
  EXPECT_EQ(elements(text, {1 << 20}), want);
}

TEST(JsonArraySplitter, SameResultForAnyChunking) {
  // Long enough for the 64-byte SIMD path, with escapes and brackets inside strings.
  std::string text = "[";
  Rng rng(7);
  for (int i = 0; i < 300; ++i) {
    if (i) text += ",";
    text +=
        R"({"relationships": [{"predicate": "on", "subject": {"name": "k\\\"nife]"}, "object": {"name": "[counter, top}"}}], "image_id": )" +
        std::to_string(i) + "}";
    if (rng.below(3) == 0) text += std::string(rng.below(70), ' ');
  }
  text += "]";
  const auto reference = split(text, {text.size()});
  ASSERT_EQ(reference.size(), 300u);
  EXPECT_TRUE(reference.back().at_close);
  for (std::vector<size_t> chunks : {std::vector<size_t>{1}, {63}, {64}, {65}, {7, 200, 1, 64}, {4096}}) {
    EXPECT_EQ(split(text, chunks), reference) << "chunk size " << chunks[0];
  }
}

TEST(JsonArraySplitter, StringsAcrossBlocksWithoutEscapes) {
  // No backslash, so every full block takes the vector path: strings holding brackets and commas
  // that open in one 64-byte block and close in a later one must carry the in-string state.
  std::string text = "[";
  Rng rng(11);
  for (int i = 0; i < 400; ++i) {
    if (i) text += ",";
    text += R"({"n": ")" + std::string(rng.below(90), ',') + R"(]}[{", "x": [1, {"y": "}"}, )" + std::to_string(i) +
            R"(], "z": ")" + std::string(rng.below(130), '{') + "\"}";
  }
  text += "]";
  const auto reference = split(text, {1});  // byte by byte: the scalar path alone
  ASSERT_EQ(reference.size(), 400u);
  for (std::vector<size_t> chunks : {std::vector<size_t>{text.size()}, {64}, {65, 3}, {4096}})
    EXPECT_EQ(split(text, chunks), reference) << "chunk size " << chunks[0];
}

TEST(JsonArraySplitter, EmptyArrayGivesOneBlankRangeAtClose) {
  auto p = split("  [ \n ]  ", {100});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].at_close);
}

void expect_error(const std::string& text, const std::string& fragment) {
  try {
    split(text, {5});
    FAIL() << "no error for: " << text;
  } catch (const JsonStructureError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("byte ", 0), 0u) << e.what();
  }
}

TEST(JsonArraySplitter, TopLevelErrorsGiveTheByteOffset) {
  expect_error("", "byte 0: unexpected end of input");
  expect_error("   x", "byte 3: expected '['");
  expect_error(R"({"a": 1})", "byte 0: expected '['");
  expect_error(R"([{"a": 1}] x)", "byte 11: unexpected 'x'");
  expect_error(R"([{"a": 1}, {"b": 2)", "not closed");
  expect_error(R"([{"a": "unterminated)", "inside a string");
  expect_error(R"([{"a": 1}})", "byte 9: expected ',' or ']'");
}

}  // namespace
}  // namespace gnnav::dataset
