#include "gnnav/runtime/search_picture.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gnnav/common/error.h"

namespace gnnav::runtime {
namespace {

namespace fs = std::filesystem;

TEST(SearchPicture, CoversObjectsOutsideTheGridAndColoursTheBestCandidate) {
  const OccupancyGrid grid(0, 0, 0.25, 6, 4, CellState::kFree);
  SearchPicture pic;
  pic.title = "test";
  pic.pixels_per_cell = 10;
  pic.path = {{0, 0}, {1, 0}, {2, 1}};
  pic.objects = {{{9, 2}, "CounterTop", 0.9, 1, 1}, {{3, 3}, "Sink", 0.2, 2, 0}, {{1, 2}, "Chair", -1, 0, 0}};
  pic.targets = {{9, 3}};
  const fs::path out = fs::path(::testing::TempDir()) / "gnnav_search_picture.png";
  write_search_png(out, grid, pic);
  const cv::Mat img = cv::imread(out.string());
  ASSERT_FALSE(img.empty());
  // Columns -1..10 (the countertop at 9 widens the picture past the 6-cell grid), 10 px each,
  // plus the legend; rows -1..4 below a title band.
  EXPECT_GE(img.cols, 12 * 10);
  EXPECT_GT(img.rows, 6 * 10);
  // The best candidate's disc is deep red (BGR), the worst pale yellow.
  const int header = img.rows - 6 * 10;
  auto at = [&](Cell c) { return img.at<cv::Vec3b>(header + (4 - c.row) * 10 + 5, (c.col + 1) * 10 + 5); };
  const cv::Vec3b best = at({9, 2}), worst = at({3, 3});
  EXPECT_GT(best[2], 200);
  EXPECT_LT(best[1], 60);
  EXPECT_GT(worst[1], 200);
  EXPECT_GT(worst[2], 200);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
}

// A home's rooms: what is not free inside a room is drawn as furniture, lighter than the wall
// outside every room, and each room has its outline.
TEST(SearchPicture, DrawsAHomesRoomsApartFromItsWalls) {
  OccupancyGrid grid(0, 0, 0.25, 8, 4, CellState::kOccupied);
  grid.set({1, 1}, CellState::kFree);
  SearchPicture pic;
  pic.pixels_per_cell = 10;
  pic.regions = {{"kitchen 0.70", {0, 0}, {3, 3}}};
  const fs::path out = fs::path(::testing::TempDir()) / "gnnav_search_picture_rooms.png";
  write_search_png(out, grid, pic);
  const cv::Mat img = cv::imread(out.string());
  ASSERT_FALSE(img.empty());
  const int header = img.rows - 6 * 10;
  auto at = [&](Cell c) { return img.at<cv::Vec3b>(header + (4 - c.row) * 10 + 5, (c.col + 1) * 10 + 5); };
  const cv::Vec3b furniture = at({2, 1}), wall = at({6, 1});
  EXPECT_GT(furniture[0], wall[0] + 30);  // lighter grey inside the room
  const cv::Vec3b edge = img.at<cv::Vec3b>(header + (4 - 0) * 10 + 9, (2 + 1) * 10 + 5);  // the room's bottom edge
  EXPECT_NE(edge, furniture);
}

TEST(SearchPicture, RefusesAnEmptyGrid) {
  EXPECT_THROW(write_search_png(fs::path(::testing::TempDir()) / "x.png", OccupancyGrid(), SearchPicture{}), Error);
}

}  // namespace
}  // namespace gnnav::runtime
