#include "gnnav/dataset/vg_reader.h"

#include <gtest/gtest.h>
#include <zip.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/dataset/ondemand_image_reader.h"
#include "test_data.h"

namespace gnnav::dataset {
namespace {

namespace fs = std::filesystem;

// threads = 1 by default: rows and ids in file order, so that two readers' tables compare exactly.
RelationshipTable read_file(const fs::path& p, bool strict = false, size_t buffer = size_t{16} << 20,
                            VgReadOptions::JsonParser parser = VgReadOptions::JsonParser::kOnDemand,
                            unsigned threads = 1) {
  auto src = open_byte_source(p.string());
  RelationshipTable t;
  VgReadOptions o;
  o.strict = strict;
  o.progress = false;
  o.buffer_bytes = buffer;
  o.parser = parser;
  o.threads = threads;
  read_vg_relationships(*src, o, t);
  return t;
}

// The relationships as strings, sorted: rows come in file order only within a thread's share.
std::vector<std::array<std::string, 3>> triplets(const RelationshipTable& t) {
  std::vector<std::array<std::string, 3>> out;
  for (const auto& r : t.rows)
    out.push_back({std::string(t.names.str(r.subject)), std::string(t.predicates.str(r.predicate)),
                   std::string(t.names.str(r.object))});
  std::sort(out.begin(), out.end());
  return out;
}

fs::path temp_path(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("gnnav_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string error_of(const fs::path& p, bool strict = false) {
  try {
    read_file(p, strict);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(VgReader, OfficialFirstFiveImages) {
  GNNAV_REQUIRE_SHARED("vg/official_first5/relationships_first5.json");
  const auto t = read_file(testing::shared_data() / "vg/official_first5/relationships_first5.json");
  EXPECT_EQ(t.images, 5u);
  EXPECT_EQ(t.relationships, 158u);
  EXPECT_EQ(t.rows.size(), 158u);
  EXPECT_EQ(t.skipped.total(), 0u);
  // The first relationship of image 1, and its synsets (v1.2 layout).
  const auto all = triplets(t);
  EXPECT_TRUE(std::binary_search(all.begin(), all.end(), std::array<std::string, 3>{"shade", "ON", "street"}));
  EXPECT_NE(t.synsets.find("shade.n.01"), StringInterner::kNotFound);
  EXPECT_EQ(t.names.count(t.names.find("man")), 26u);  // "man" is named 26 times in images 1-5
}

TEST(VgReader, Version10Layout) {
  // v1.0 has "id" keys and no synsets; its first five images hold 156 relationships (v1.2 later
  // added two to image 1).
  GNNAV_REQUIRE_SHARED("vg/official_first5/relationships_v1.0_first5.json");
  const auto b = read_file(testing::shared_data() / "vg/official_first5/relationships_v1.0_first5.json");
  EXPECT_EQ(b.images, 5u);
  EXPECT_EQ(b.relationships, 156u);
  EXPECT_EQ(b.skipped.total(), 0u);
  ASSERT_EQ(b.rows.size(), 156u);
  const auto all = triplets(b);
  EXPECT_TRUE(std::binary_search(all.begin(), all.end(), std::array<std::string, 3>{"shade", "on", "street"}));
  for (const auto& r : b.rows) EXPECT_EQ(r.subject_synset, RawRelationship::kNoSynset);
}

TEST(VgReader, SmallBufferGivesTheSameResult) {
  // A 4 KiB buffer forces many refills and one image larger than the buffer (growth).
  const fs::path sample = fs::path(GNNAV_SOURCE_DIR) / "dataset/sample/household_relationships.json";
  const auto a = read_file(sample), b = read_file(sample, false, 4096);
  EXPECT_EQ(a.images, 40u);
  EXPECT_EQ(triplets(a), triplets(b));
}

TEST(VgReader, GzipAndZipReadLikeThePlainFile) {
  const fs::path sample = fs::path(GNNAV_SOURCE_DIR) / "dataset/sample/household_relationships.json";
  const std::string bytes = read_whole_file(sample);
  const fs::path gz = temp_path("rel.json.gz");
  {
    gzFile f = gzopen(gz.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size())), static_cast<int>(bytes.size()));
    gzclose(f);
  }
  const fs::path zp = temp_path("relationships.json.zip");
  {
    fs::remove(zp);
    int err = 0;
    zip_t* z = zip_open(zp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    ASSERT_NE(z, nullptr);
    zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    ASSERT_GE(zip_file_add(z, "relationships.json", s, ZIP_FL_OVERWRITE), 0);
    ASSERT_EQ(zip_close(z), 0);
  }
  const auto plain = read_file(sample);
  EXPECT_EQ(triplets(read_file(gz)), triplets(plain));
  EXPECT_EQ(triplets(read_file(zp)), triplets(plain));

  // A truncated gzip stream is a clear error, not a short read.
  const std::string gz_bytes = read_whole_file(gz);
  const fs::path cut = temp_path("cut.json.gz");
  write_file_atomically(cut, std::string_view(gz_bytes).substr(0, gz_bytes.size() / 2));
  const std::string msg = error_of(cut);
  EXPECT_NE(msg.find("byte"), std::string::npos) << msg;
}

TEST(VgReader, BrokenDocumentsStopWithTheByteOffset) {
  const fs::path dir = testing::fixtures() / "broken";
  struct Case {
    const char* file;
    const char* fragment;
  };
  for (const Case& c : std::initializer_list<Case>{{"truncated.json", "not closed"},
                                                   {"not_json.json", "byte 0: expected '['"},
                                                   {"empty_array.json", "empty"},
                                                   {"empty_file.json", "byte 0: unexpected end of input"},
                                                   {"non_utf8.json", "byte 64: invalid UTF-8"},
                                                   {"trailing_garbage.json", "byte 235: unexpected 'g'"},
                                                   {"missing_colon.json", "byte 33: invalid JSON"},
                                                   {"trailing_comma.json", "trailing comma"},
                                                   {"top_level_object.json", "expected '['"},
                                                   {"wrong_closing_bracket.json", "expected ',' or ']'"},
                                                   {"bad_escape.json", "invalid JSON"},
                                                   {"invalid_literal.json", "invalid JSON"}}) {
    const std::string msg = error_of(dir / c.file);
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.file << ": " << msg;
    EXPECT_NE(msg.find(c.file), std::string::npos) << "names the file: " << msg;
  }
}

TEST(VgReader, BadRecordsAreSkippedAndCountedOrStrictErrors) {
  const fs::path dir = testing::fixtures() / "broken";
  struct Case {
    const char* file;
    SkipReason reason;
    uint64_t count;
  };
  for (const Case& c : std::initializer_list<Case>{{"record_wrong_type.json", SkipReason::kNameNotString, 1},
                                                   {"record_missing_subject.json", SkipReason::kMissingSubject, 1},
                                                   {"record_empty_name.json", SkipReason::kEmptyName, 2},
                                                   {"record_image_not_object.json", SkipReason::kImageNotObject, 1}}) {
    const auto t = read_file(dir / c.file);
    EXPECT_EQ(t.skipped.by_reason[static_cast<size_t>(c.reason)], c.count) << c.file;
    EXPECT_EQ(t.skipped.total(), c.count) << c.file;
    EXPECT_EQ(t.rows.size(), 1u) << c.file << ": the good record is kept";
    const std::string msg = error_of(dir / c.file, /*strict=*/true);
    EXPECT_NE(msg.find("--strict"), std::string::npos) << c.file << ": " << msg;
    EXPECT_NE(msg.find("byte "), std::string::npos) << msg;
  }
}

// Every string of an interner in id order, with its count: equal only when both readers met the
// same strings in the same order.
std::vector<std::pair<std::string, uint64_t>> strings_of(const StringInterner& s) {
  std::vector<std::pair<std::string, uint64_t>> out;
  for (uint32_t i = 0; i < s.size(); ++i) out.emplace_back(std::string(s.str(i)), s.count(i));
  return out;
}

void expect_same_table(const RelationshipTable& a, const RelationshipTable& b, const std::string& what) {
  EXPECT_EQ(a.images, b.images) << what;
  EXPECT_EQ(a.relationships, b.relationships) << what;
  EXPECT_EQ(strings_of(a.names), strings_of(b.names)) << what;
  EXPECT_EQ(strings_of(a.predicates), strings_of(b.predicates)) << what;
  EXPECT_EQ(strings_of(a.synsets), strings_of(b.synsets)) << what;
  ASSERT_EQ(a.rows.size(), b.rows.size()) << what;
  for (size_t i = 0; i < a.rows.size(); ++i) {
    const RawRelationship &x = a.rows[i], &y = b.rows[i];
    EXPECT_TRUE(x.subject == y.subject && x.object == y.object && x.predicate == y.predicate &&
                x.subject_synset == y.subject_synset && x.object_synset == y.object_synset)
        << what << ": row " << i;
  }
  for (size_t r = 0; r < a.skipped.by_reason.size(); ++r)
    EXPECT_EQ(a.skipped.by_reason[r], b.skipped.by_reason[r]) << what << ": skip reason " << r;
}

void expect_both_parsers_agree(const fs::path& p) {
  const auto fast = read_file(p, false, size_t{16} << 20, VgReadOptions::JsonParser::kOnDemand);
  const auto dom = read_file(p, false, size_t{16} << 20, VgReadOptions::JsonParser::kDom);
  expect_same_table(fast, dom, p.string());
}

// Images that the On-Demand reader must hand to the DOM reader, and ones it must take itself:
// each is its own image in one file, so the interning order across them is tested as well.
const char* const kHandedOver[] = {
    R"({"relationships": [{"predicate": "on", "subject": {"name": "cup", "synsets": ["cup.n.01"]}, "object": {"names": ["table"]}, "predicate": "near"}]})",
    R"({"relationships": [{"predicate": "on", "subj\u0065ct": {"name": "cup"}, "object": {"name": "table"}}]})",
    R"({"relationships": [{"predicate": "on", "subject": {"name": "cup"}, "object": {"name": "table"}, "box": 1e3}]})",
    R"({"relationships": [{"predicate": "on", "subject": {"name": "cup"}, "object": {"name": "table"}, "id": 12345678901234567890}]})",
    R"({"relationships": [{"predicate": "on", "subject": {"name": "cup"}}, {"predicate": "by", "subject": {"name": "lamp"}, "object": {"name": "bed"}}]})",
    R"({"relationships": [{"predicate": "on", "subject": {"name": 7, "names": ["mug"]}, "object": {"name": "desk"}}]})",
    R"({"relationships": [{"predicate": "on", "subject": {"name": "cup", "synsets": "cup.n.01"}, "object": {"name": "sink", "synsets": ["", 3, "sink.n.01"]}}]})",
    R"({"relationships": [], "relationships": [{"predicate": "on", "subject": {"name": "cup"}, "object": {"name": "shelf"}}]})",
    R"({"image_id": 3})",
    R"([1, 2])",
};
const char* const kTakenByTheFastPath[] = {
    R"({"relationships": [{"predicate": "ON", "object": {"name": "Table", "synsets": ["table.n.02"]}, "subject": {"names": ["coffee cup", "cup"], "synsets": ["", "cup.n.01"]}, "relationship_id": 7, "synsets": ["along.r.01"]}], "image_id": 9})",
    R"({"image_id": -1, "relationships": [{"subject": {"name": "caf\u00e9 chair", "x": 0.5, "y": -0.0, "merged_object_ids": [1, 2], "attributes": null, "ok": true}, "object": {"name": "floor\n"}, "predicate": "on \"top\""}]})",
    R"( { "relationships" : [ ] , "id" : 4 } )",
    // Read, but a name without a word makes the DOM reader skip the record: the reader's caller
    // (vg_reader.cpp) checks that and hands the image over.
    R"({"relationships": [{"predicate": "on", "subject": {"name": "!!"}, "object": {"name": "table"}}]})",
    R"({"relationships": [{"predicate": " ", "subject": {"name": "pan"}, "object": {"name": "stove"}}]})",
};

std::string image_file_text() {
  std::string text = "[";
  for (const char* image : kHandedOver) text += std::string(image) + ",\n";
  for (const char* image : kTakenByTheFastPath) text += std::string(image) + ",\n";
  text.resize(text.size() - 2);
  return text + "]";
}

TEST(VgReader, OnDemandReaderTakesWellFormedImagesAndHandsTheRestToTheDomReader) {
  OnDemandImageReader reader;
  const auto read = [&](const char* image) {
    std::string padded(image);
    const size_t len = padded.size();
    padded.resize(len + 64, ' ');  // simdjson reads up to SIMDJSON_PADDING bytes past the end
    return reader.read(padded.data(), len, padded.size());
  };
  for (const char* image : kHandedOver) EXPECT_FALSE(read(image)) << image;
  for (const char* image : kTakenByTheFastPath) EXPECT_TRUE(read(image)) << image;
  ASSERT_TRUE(read(kTakenByTheFastPath[1]));
  ASSERT_EQ(reader.records().rows.size(), 1u);
  EXPECT_EQ(reader.records().rows[0].subject, "caf\u00e9 chair") << "escapes in names are decoded";
  EXPECT_EQ(reader.records().rows[0].object, "floor\n");
  EXPECT_EQ(reader.records().rows[0].predicate, "on \"top\"");
  ASSERT_TRUE(read(kTakenByTheFastPath[0]));
  EXPECT_EQ(reader.records().rows[0].subject, "coffee cup") << "the first of \"names\"";
  EXPECT_EQ(reader.records().rows[0].subject_synset, "cup.n.01") << "the first non-empty synset";
  EXPECT_TRUE(reader.records().rows[0].object_synset_first);
  std::string deep = R"({"relationships": [], "x": )" + std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_FALSE(read(deep.c_str())) << "deep nesting goes to the DOM reader, not down the stack";
}

TEST(VgReader, OnDemandAndDomReadersGiveTheSameTable) {
  const fs::path p = temp_path("parser_corners.json");
  gnnav::write_file_atomically(p.string(), image_file_text());
  expect_both_parsers_agree(p);
  const auto t = read_file(p);
  EXPECT_EQ(t.images, std::size(kHandedOver) + std::size(kTakenByTheFastPath));
  EXPECT_GT(t.skipped.total(), 0u);
  for (const char* f : {"record_wrong_type.json", "record_missing_subject.json", "record_empty_name.json",
                        "record_image_not_object.json"})
    expect_both_parsers_agree(testing::fixtures() / "broken" / f);
}

// A file of `images` images of 1-12 relationships over a few dozen names. The images in `bad`
// end with a record whose subject name is empty (an error with strict); the first of them is
// slow, 4,000 relationships before it, so that the later ones fail first on other threads.
std::string many_images(int images, const std::vector<int>& bad = {}) {
  const char* const names[] = {"cup", "table", "man", "shirt", "window", "lamp", "bed", "book", "floor"};
  std::string text = "[";
  uint64_t x = 88172645463325252ull;
  const auto draw = [&x](uint64_t n) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return x % n;
  };
  for (int i = 0; i < images; ++i) {
    text += R"({"image_id": )" + std::to_string(i) + R"(, "relationships": [)";
    const bool broken = std::find(bad.begin(), bad.end(), i) != bad.end();
    const uint64_t n = !broken ? 1 + draw(12) : i == bad.front() ? 4000 : 1;
    for (uint64_t r = 0; r < n; ++r) {
      const std::string subject = broken && r + 1 == n ? "" : std::string(names[draw(9)]) + std::to_string(draw(40));
      text += std::string(r ? ", " : "") + R"({"relationship_id": )" + std::to_string(draw(1000000)) +
              R"(, "predicate": "on", "subject": {"name": ")" + subject +
              R"(", "x": 3, "y": 4.5}, "object": {"name": ")" + names[draw(9)] + R"(", "synsets": ["thing.n.01"]}})";
    }
    text += i + 1 < images ? "]},\n" : "]}";
  }
  return text + "]";
}

// The threads take the images as the reader finds them, so which thread reads which image
// changes from run to run: the relationships and counts must not.
TEST(VgReader, AnyThreadsAndBufferGiveTheSameRelationships) {
  const fs::path p = temp_path("many_images.json");
  gnnav::write_file_atomically(p.string(), many_images(3000));
  const auto one = read_file(p);
  ASSERT_EQ(one.images, 3000u);
  for (unsigned threads : {2u, 3u, 4u})
    for (size_t buffer : {size_t{4096}, size_t{100000}, size_t{16} << 20}) {
      const auto t = read_file(p, false, buffer, VgReadOptions::JsonParser::kOnDemand, threads);
      const std::string what = std::to_string(threads) + " threads, buffer " + std::to_string(buffer);
      EXPECT_EQ(t.images, one.images) << what;
      EXPECT_EQ(t.relationships, one.relationships) << what;
      EXPECT_EQ(triplets(t), triplets(one)) << what;
    }
}

// The error of reading `p` with --strict on `threads` threads and a 64 kB buffer ("" if none).
std::string strict_error(const fs::path& p, unsigned threads) {
  try {
    read_file(p, /*strict=*/true, 65536, VgReadOptions::JsonParser::kOnDemand, threads);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The error of the earliest bad image, whichever thread meets which first.
TEST(VgReader, TheEarliestErrorIsReportedWhateverTheThreads) {
  const fs::path p = temp_path("two_bad_images.json");
  std::vector<int> bad = {2100};
  for (int i = 2101; i < 2200; ++i) bad.push_back(i);
  gnnav::write_file_atomically(p.string(), many_images(3000, bad));
  for (int run = 0; run < 10; ++run)
    for (unsigned threads : {2u, 4u}) {
      const std::string msg = strict_error(p, threads);
      EXPECT_NE(msg.find("of image #2100 (image_id 2100)"), std::string::npos) << threads << " threads: " << msg;
    }
  // A broken document after a bad image: the image's error comes first.
  std::string text = many_images(3000, {2100});
  text.resize(text.size() - 1);  // the closing ']'
  const fs::path q = temp_path("bad_image_then_truncated.json");
  gnnav::write_file_atomically(q.string(), text + ", {\"relationships\": [");
  for (unsigned threads : {1u, 2u}) {
    const std::string msg = strict_error(q, threads);
    EXPECT_NE(msg.find("of image #2100"), std::string::npos) << threads << " threads: " << msg;
  }
  // The source itself failing while the workers hold images (a gzip stream cut short): the
  // source's error, and the workers stop.
  const fs::path gz = temp_path("many_images_cut.json.gz");
  {
    const std::string good = many_images(3000);
    gzFile f = gzopen(gz.c_str(), "wb1");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(gzwrite(f, good.data(), static_cast<unsigned>(good.size())), static_cast<int>(good.size()));
    gzclose(f);
    const std::string bytes = read_whole_file(gz);
    write_file_atomically(gz, std::string_view(bytes).substr(0, bytes.size() * 3 / 4));
  }
  for (unsigned threads : {2u, 4u}) {
    std::string msg;
    try {
      read_file(gz, false, 65536, VgReadOptions::JsonParser::kOnDemand, threads);
    } catch (const Error& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find("many_images_cut.json.gz"), std::string::npos) << threads << " threads: " << msg;
  }
}

// The vectorised number check against the plain one, on every token of up to 5 bytes over an
// alphabet of digits, signs, points, exponents and whitespace, and on longer random ones; the
// bytes after each token are digits, which must not be taken for the token's.
TEST(VgReader, PaddedNumberCheckAgreesWithThePlainOne) {
  const std::string alphabet = "0019-.e \nx";
  std::string buffer(64, '7');
  const auto check = [&](const std::string& token) {
    std::copy(token.begin(), token.end(), buffer.begin());
    const std::string_view t(buffer.data(), token.size());
    ASSERT_EQ(is_plain_json_number_padded(t), is_plain_json_number(t)) << "'" << token << "'";
  };
  std::string token;
  const auto all_up_to = [&](auto&& self, size_t left) -> void {
    check(token);
    if (left == 0) return;
    for (char c : alphabet) {
      token.push_back(c);
      self(self, left - 1);
      token.pop_back();
    }
  };
  all_up_to(all_up_to, 5);
  uint64_t x = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 200000; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    token.assign(1 + x % 24, '1');
    for (char& c : token) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      c = (x % 8 != 0) ? static_cast<char>('0' + x % 10) : alphabet[(x >> 8) % alphabet.size()];
    }
    check(token);
  }
  EXPECT_TRUE(is_plain_json_number_padded(std::string_view(buffer.data(), 0)) == false);
}

TEST(VgReader, OnDemandAndDomReadersAgreeOnRealData) {
  GNNAV_REQUIRE_SHARED("vg/vg150_test5k/relationships.json");
  expect_both_parsers_agree(testing::shared_data() / "vg/vg150_test5k/relationships.json");
  expect_both_parsers_agree(testing::shared_data() / "vg/official_first5/relationships_first5.json");
  expect_both_parsers_agree(testing::shared_data() / "vg/official_first5/relationships_v1.0_first5.json");
}

}  // namespace
}  // namespace gnnav::dataset
