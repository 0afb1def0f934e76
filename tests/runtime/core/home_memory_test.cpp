// The home's memory: the Bayesian update against numbers worked by hand, forgetting, the
// same-day rules, attribution of a detection to a place, and the file's refusals.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/home_memory_file.h"

namespace gnnav::runtime {
namespace {

const std::vector<std::string> kPlaces = {"table", "shelf", "sofa"};
const std::vector<double> kShares = {0.5, 0.3, 0.2};

TEST(HomeMemory, UpdateMatchesHandWorkedNumbers) {
  HomeMemory m(1, {/*prior_strength=*/2.0, /*half_life_days=*/1.0, /*miss_weight=*/0.5});
  // Prior pseudo-counts: 2 * (0.5, 0.3, 0.2) = (1.0, 0.6, 0.4).
  // Keys found on the sofa today: (1.0, 0.6, 1.4) / 3.
  m.add({"keys", "sofa", 4.0, MemoryKind::kFound});
  auto b = m.belief("keys", kPlaces, kShares, 4.0);
  EXPECT_NEAR(b[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(b[1], 0.6 / 3, 1e-12);
  EXPECT_NEAR(b[2], 1.4 / 3, 1e-12);
  // Then the table searched without them (weight 1, miss weight 0.5: m = 0.5): the others share
  // 0.5 in proportion, shelf 0.6 + 0.5 * 0.6 / 2 = 0.75, sofa 1.4 + 0.5 * 1.4 / 2 = 1.75.
  m.add({"keys", "table", 4.0, MemoryKind::kMissed});
  b = m.belief("keys", kPlaces, kShares, 4.0);
  EXPECT_NEAR(b[0], 1.0 / 3.5, 1e-12);
  EXPECT_NEAR(b[1], 0.75 / 3.5, 1e-12);
  EXPECT_NEAR(b[2], 1.75 / 3.5, 1e-12);
  // A day later the find weighs half (half-life 1 day): (1.0, 0.6, 0.9) before the miss of
  // weight 0.5 * 0.5 = 0.25: shelf 0.6 + 0.25 * 0.6 / 1.5 = 0.7, sofa 0.9 + 0.25 * 0.9 / 1.5 = 1.05.
  b = m.belief("keys", kPlaces, kShares, 5.0);
  EXPECT_NEAR(b[0], 1.0 / 2.75, 1e-12);
  EXPECT_NEAR(b[1], 0.7 / 2.75, 1e-12);
  EXPECT_NEAR(b[2], 1.05 / 2.75, 1e-12);
}

TEST(HomeMemory, WithoutRecordsThePriorIsKeptExactly) {
  HomeMemory m(1);
  EXPECT_EQ(m.belief("keys", kPlaces, kShares, 0.0), kShares);
  m.add({"keys", "garage", 0.0, MemoryKind::kFound});  // a place that is not a candidate
  m.add({"remote", "sofa", 0.0, MemoryKind::kFound});  // another type
  EXPECT_EQ(m.belief("keys", kPlaces, kShares, 0.0), kShares);
}

TEST(HomeMemory, AnOldFindLosesToANewerOne) {
  HomeMemory m(1, {2.0, 3.0, 0.5});
  m.add({"keys", "table", 0.0, MemoryKind::kFound});
  m.add({"keys", "sofa", 6.0, MemoryKind::kFound});
  const auto b = m.belief("keys", kPlaces, {1.0 / 3, 1.0 / 3, 1.0 / 3}, 6.0);
  EXPECT_GT(b[2], b[0]) << "the newer find (day 6) beats the older one (day 0, a quarter of its weight)";
  EXPECT_NEAR(b[0] / b[1], (2.0 / 3 + 0.25) / (2.0 / 3), 1e-9);
  // Without forgetting the two finds would tie.
  HomeMemory flat(1, {2.0, 1e12, 0.5});
  flat.add(m.records());
  const auto f = flat.belief("keys", kPlaces, {1.0 / 3, 1.0 / 3, 1.0 / 3}, 6.0);
  EXPECT_NEAR(f[0], f[2], 1e-9);
}

TEST(HomeMemory, RemembersWhereOnThePlaceItWasLastFound) {
  HomeMemory m(1);
  EXPECT_FALSE(m.last_position("keys", "table"));
  m.add({"keys", "table", 1.0, MemoryKind::kFound, Eigen::Vector3f(1, 0.8f, 2)});
  m.add({"keys", "table", 3.0, MemoryKind::kFound, Eigen::Vector3f(1.5f, 0.8f, 2)});
  m.add({"keys", "table", 2.0, MemoryKind::kFound, Eigen::Vector3f(0, 0.8f, 2)});
  m.add({"keys", "table", 4.0, MemoryKind::kMissed});
  ASSERT_TRUE(m.last_position("keys", "table"));
  EXPECT_EQ(*m.last_position("keys", "table"), Eigen::Vector3f(1.5f, 0.8f, 2)) << "the latest find's, day 3";
  EXPECT_FALSE(m.last_position("keys", "sofa"));
  EXPECT_FALSE(m.last_position("remote", "table"));
}

TEST(HomeMemory, OneDayCountsOnceAndAFindOverridesAMiss) {
  HomeMemory m(1);
  m.add({"keys", "sofa", 2.0, MemoryKind::kMissed});
  m.add({"keys", "sofa", 2.0, MemoryKind::kFound});
  m.add({"keys", "sofa", 2.0, MemoryKind::kFound});
  m.add({"keys", "sofa", 2.0, MemoryKind::kMissed});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.records()[0].kind, MemoryKind::kFound);
  m.add({"keys", "sofa", 3.0, MemoryKind::kFound});
  EXPECT_EQ(m.size(), 2u);
  EXPECT_EQ(m.labels_at("sofa"), std::vector<std::string>{"keys"});
  EXPECT_EQ(m.forget("keys"), 2u);
  EXPECT_TRUE(m.empty());
  EXPECT_THROW(m.add({"", "sofa", 0.0, MemoryKind::kFound}), Error);
  EXPECT_THROW(HomeMemory(1, {0.0, 1.0, 0.5}), Error);
}

SceneGraph living_room() {
  SceneGraph g;
  auto place = [&](const char* key, Eigen::Vector3f lo, Eigen::Vector3f hi) {
    SceneObject o;
    o.label = key;
    o.key = key;
    o.position = (lo + hi) / 2;
    o.box = Box3{lo, hi};
    o.stationary = true;
    return g.add(o);
  };
  place("table", {0, 0, 0}, {1, 0.7f, 1});
  place("cabinet", {3, 0, 0}, {4, 0.9f, 1});
  place("drawer", {3.2f, 0.6f, 0.2f}, {3.8f, 0.8f, 0.8f});  // within the cabinet
  return g;
}

TEST(HomeMemory, DetectionsAreAttributedToTheFurnitureTheyRestOn) {
  const SceneGraph g = living_room();
  EXPECT_EQ(attribute_place(g, {0.5f, 0.75f, 0.5f}, -1), 0) << "on the table";
  EXPECT_EQ(attribute_place(g, {3.5f, 0.7f, 0.5f}, -1), 2) << "in the drawer, the smaller box";
  EXPECT_EQ(attribute_place(g, {3.1f, 0.3f, 0.5f}, -1), 1) << "in the cabinet, below the drawer";
  EXPECT_EQ(attribute_place(g, {2.0f, 0.7f, 3.0f}, -1), -1) << "in the middle of the room";
  EXPECT_EQ(attribute_place(g, {2.0f, 0.7f, 3.0f}, 1), 1) << "its parent says where";
}

TEST(HomeMemory, TheRecorderFindsAndMisses) {
  const SceneGraph g = living_room();
  HomeMemory m(home_fingerprint(g));
  m.add({"remote", "cabinet", 0.0, MemoryKind::kFound});
  MemoryRecorder r(&m, "keys", 1.0);
  r.seen(g, "book", {0.5f, 0.75f, 0.5f});
  r.seen(g, "book", {0.6f, 0.75f, 0.5f});  // the same book seen again
  r.looked_at(g, 0);
  r.looked_at(g, 1);
  const auto recs = r.records();
  ASSERT_EQ(recs.size(), 4u);
  EXPECT_EQ(recs[0].label, "book");
  EXPECT_EQ(recs[0].kind, MemoryKind::kFound);
  // The table: no keys. The cabinet: no keys, and no remote, which memory expected there.
  EXPECT_EQ(recs[1].label + "@" + recs[1].place, "keys@table");
  EXPECT_EQ(recs[2].label + "@" + recs[2].place, "keys@cabinet");
  EXPECT_EQ(recs[3].label + "@" + recs[3].place, "remote@cabinet");
  for (size_t i = 1; i < recs.size(); ++i) EXPECT_EQ(recs[i].kind, MemoryKind::kMissed);
}

TEST(HomeMemory, TheFingerprintNamesTheFurniture) {
  SceneGraph a = living_room(), b = living_room();
  EXPECT_EQ(home_fingerprint(a), home_fingerprint(b));
  SceneObject chair;
  chair.label = "chair";
  chair.stationary = true;
  b.add(chair);
  EXPECT_NE(home_fingerprint(a), home_fingerprint(b));
  SceneObject cup;  // small things do not change the home
  cup.label = "cup";
  a.add(cup);
  EXPECT_EQ(home_fingerprint(a), home_fingerprint(living_room()));
}

HomeMemory sample_memory(size_t n) {
  HomeMemory m(0xabcdef);
  for (size_t i = 0; i < n; ++i) {
    const bool found = i % 3 != 0;
    std::optional<Eigen::Vector3f> at;
    if (found && i % 2 == 0) at = Eigen::Vector3f(0.25f * static_cast<float>(i % 7), 0.9f, -1.5f);
    m.add({"type" + std::to_string(i % 37), "place" + std::to_string(i % 23), static_cast<double>(i / 50),
           found ? MemoryKind::kFound : MemoryKind::kMissed, at});
  }
  return m;
}

TEST(HomeMemoryFile, RoundTripsAndReplacesAtomically) {
  const auto path = std::filesystem::temp_directory_path() / ("gnnav_memory_" + std::to_string(::getpid()) + ".gnnm");
  const HomeMemory m = sample_memory(1000);
  ASSERT_EQ(m.size(), 1000u);
  save_home_memory(m, path);
  const HomeMemory back = load_home_memory(path, 0xabcdef);
  ASSERT_EQ(back.size(), m.size());
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(back.records()[i].label, m.records()[i].label);
    EXPECT_EQ(back.records()[i].place, m.records()[i].place);
    EXPECT_EQ(back.records()[i].day, m.records()[i].day);
    EXPECT_EQ(back.records()[i].kind, m.records()[i].kind);
    ASSERT_EQ(back.records()[i].position.has_value(), m.records()[i].position.has_value());
    if (m.records()[i].position) {
      EXPECT_EQ(*back.records()[i].position, *m.records()[i].position);
    }
  }
  EXPECT_EQ(back.fingerprint(), m.fingerprint());
  std::filesystem::remove(path);
}

// Re-seals a changed file with a valid checksum, so a test reaches the checks behind it.
std::string reseal(std::string bytes) {
  const uint64_t h = fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  return bytes;
}

void expect_refused(const std::string& bytes, const std::string& why, std::optional<uint64_t> home = std::nullopt) {
  try {
    parse_home_memory(bytes, "home.gnnm", home);
    ADD_FAILURE() << "accepted a bad file; expected: " << why;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("home.gnnm: byte "), std::string::npos) << msg;
    EXPECT_NE(msg.find(why), std::string::npos) << msg;
  }
}

TEST(HomeMemoryFile, RefusesCorruptAndForeignFiles) {
  const std::string good = serialize_home_memory(sample_memory(40));
  EXPECT_EQ(parse_home_memory(good, "home.gnnm", 0xabcdef).size(), 40u);
  expect_refused("", "expected the magic");
  expect_refused("GNNAVMEM", "ends early");
  expect_refused("not a memory at all, but long enough", "expected the magic");
  std::string flipped = good;
  flipped[40] ^= 0x20;
  expect_refused(flipped, "checksum does not match");
  expect_refused(good.substr(0, good.size() - 3), "checksum does not match");
  std::string version = good;
  version[8] = 9;
  expect_refused(reseal(version), "format version 9, expected 1");
  expect_refused(good, "made in another home", 0x1234);
  std::string index = good;
  std::memset(index.data() + index.size() - 8 - 17, 0xff, 4);  // the last record's type index
  expect_refused(reseal(index), "names no type, place or kind");
  std::string tail = good.substr(0, good.size() - 8) + "x" + good.substr(good.size() - 8);
  expect_refused(reseal(tail), "expected the checksum after the last record");
}

}  // namespace
}  // namespace gnnav::runtime
