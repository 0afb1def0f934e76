// P(room | target) from word vectors (room_prior.h) on hand-made vectors whose geometry says
// the answer, and the learned prior weighed by it (ModelPrior::use_rooms) on the tiny model:
// the likely room's furniture first, the model's order inside each room, one room unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "gnnav/common/error.h"
#include "gnnav/runtime/area_prior.h"
#include "gnnav/runtime/room_prior.h"
#include "test_data.h"

namespace gnnav::runtime {
namespace {

// 3-d vectors: the vocabulary lies around (1, 1, 0), the direction "kitchen" shares with every
// household word; "garage" is (0, 0, 1); soap and sink lean one way, knife and countertop the other.
models::WordVectors vectors() {
  const std::vector<std::string> words = {"kitchen", "garage", "bathroom", "room",       "plate",
                                          "soap",    "sink",   "knife",    "countertop", "cup"};
  const std::vector<float> v = {1,    1, 0,    0,    0, 1, 0.2f, 1,    0.1f, 1, 0,    0.3f, 0.5f, 0.5f, 0.7f,
                                0.3f, 1, 0.1f, 0.2f, 1, 0, 1,    0.3f, 0,    1, 0.2f, 0,    1,    1,    0.1f};
  return models::WordVectors::from_rows(3, words, v);
}
const std::vector<std::string> kVocabulary = {"cup", "countertop", "knife", "sink", "soap"};

double cosine(const models::WordVectors& w, const char* a, const char* b) {
  const float *x = w.find(a), *y = w.find(b);
  double d = 0, nx = 0, ny = 0;
  for (int k = 0; k < 3; ++k) d += double(x[k]) * y[k], nx += double(x[k]) * x[k], ny += double(y[k]) * y[k];
  return d / std::sqrt(nx * ny);
}

TEST(RoomPrior, ARoomNearEveryWordDoesNotWinForATargetThatIsNearerTheOther) {
  const auto w = vectors();
  ASSERT_GT(cosine(w, "plate", "kitchen"), cosine(w, "plate", "garage"));  // raw similarity says kitchen
  const RoomPrior rooms(w, kVocabulary);
  const auto s = rooms.shares("plate", {{"kitchen", {}}, {"garage", {}}});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0] + s[1], 1.0, 1e-12);
  EXPECT_GT(s[1], 0.9);  // centred on the vocabulary, garage is where plate stands out
}

TEST(RoomPrior, TheFurnitureTellsTwoRoomsOfOneNameApart) {
  const auto w = vectors();
  const RoomPrior rooms(w, kVocabulary);
  const auto s = rooms.shares("soap", {{"room", {"countertop", "knife"}}, {"room", {"sink"}}});
  EXPECT_GT(s[1], s[0]);
  RoomPriorOptions no_context;
  no_context.context_weight = 0;
  const auto flat =
      RoomPrior(w, kVocabulary, no_context).shares("soap", {{"room", {"countertop"}}, {"room", {"sink"}}});
  EXPECT_DOUBLE_EQ(flat[0], flat[1]);
}

TEST(RoomPrior, SharpnessZeroAndUnknownNamesLeaveTheRoomsEqual) {
  const auto w = vectors();
  RoomPriorOptions flat;
  flat.sharpness = 0;
  for (const auto& s : {RoomPrior(w, kVocabulary, flat).shares("soap", {{"kitchen", {}}, {"bathroom", {}}}),
                        RoomPrior(w, kVocabulary).shares("zzz", {{"kitchen", {}}, {"bathroom", {}}}),
                        RoomPrior(w, kVocabulary).shares("soap", {{"kitchen", {}}, {"attic", {}}})})
    EXPECT_DOUBLE_EQ(s[0], 0.5);
  EXPECT_TRUE(std::isnan(RoomPrior(w, kVocabulary).score("soap", {"attic", {}})));
}

TEST(RoomPrior, RefusesOptionsOutOfRange) {
  const auto w = vectors();
  RoomPriorOptions bad;
  bad.sharpness = -1;
  EXPECT_THROW(RoomPrior(w, kVocabulary, bad), Error);
  bad = {};
  bad.context_weight = std::nan("");
  EXPECT_THROW(RoomPrior(w, kVocabulary, bad), Error);
}

KnownObject piece(const RuntimeModel& m, const char* label, float x, const char* room) {
  KnownObject k;
  k.label = label;
  k.category = *m.category(label);
  k.position = {x, 0.5f, 0};
  k.room = room;
  return k;
}

TEST(ModelPrior, WeighsTheLikelyRoomFirstAndKeepsTheModelsOrderInsideEachRoom) {
  const auto model = RuntimeModel::load(::gnnav::testing::fixtures() / "models" / "tiny.safetensors");
  const std::vector<KnownObject> known = {piece(model, "countertop", 0, "kitchen"), piece(model, "sink", 3, "bathroom"),
                                          piece(model, "cabinet", 0.5f, "kitchen"),
                                          piece(model, "stove", 9, "kitchen")};
  const int32_t soap = *model.category("soap");
  ModelPrior plain(model, known, soap);
  const std::vector<Ranked> before = plain.rank();
  ASSERT_EQ(before.front().object, 1);  // the model alone puts the sink first
  // Word vectors in which soap is the kitchen's (washing-up) and the rest the bathroom's.
  const auto w = models::WordVectors::from_rows(2, {"kitchen", "bathroom", "soap", "knife", "cup"},
                                                {1, 0, 0, 1, 1, 0.1f, 0.1f, 1, 0.2f, 1});
  const RoomPrior rooms(w, model.vocabulary());
  ModelPrior weighed(model, known, soap);
  weighed.use_rooms(rooms, "soap");
  const std::vector<Ranked> after = weighed.rank();
  ASSERT_EQ(after.size(), before.size());
  EXPECT_EQ(after.back().object, 1);  // the bathroom's sink last, whatever the model's order
  double sum = 0;
  for (const Ranked& r : after) sum += r.share;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  std::vector<int> kitchen_before, kitchen_after;
  for (const Ranked& r : before)
    if (r.object != 1) kitchen_before.push_back(r.object);
  for (const Ranked& r : after)
    if (r.object != 1) kitchen_after.push_back(r.object);
  EXPECT_EQ(kitchen_before, kitchen_after);
  // A detection near the sink belongs to the bathroom, after the kitchen too.
  Detection towel;
  towel.label = "towel";
  towel.category = *model.category("towel");
  towel.position = {3.2f, 0.5f, 0};
  towel.stationary = true;
  weighed.observe({towel});
  const std::vector<Ranked>& now = weighed.rank();
  ASSERT_EQ(now.size(), known.size() + 1);
  EXPECT_TRUE(now[now.size() - 1].object == 4 || now[now.size() - 2].object == 4);
}

TEST(ModelPrior, OneRoomRanksAsWithoutRooms) {
  const auto model = RuntimeModel::load(::gnnav::testing::fixtures() / "models" / "tiny.safetensors");
  const std::vector<KnownObject> known = {piece(model, "countertop", 0, "kitchen"), piece(model, "sink", 3, "kitchen")};
  const int32_t soap = *model.category("soap");
  const auto w = models::WordVectors::from_rows(2, {"kitchen", "soap", "cup"}, {1, 0, 0, 1, 1, 0.2f});
  const RoomPrior rooms(w, model.vocabulary());
  ModelPrior plain(model, known, soap), weighed(model, known, soap);
  weighed.use_rooms(rooms, "soap");
  const auto a = plain.rank(), b = weighed.rank();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].object, b[i].object);
    EXPECT_DOUBLE_EQ(a[i].share, b[i].share);
  }
}

}  // namespace
}  // namespace gnnav::runtime
