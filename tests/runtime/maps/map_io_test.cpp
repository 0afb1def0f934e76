#include "gnnav/runtime/map_io.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gnnav/common/error.h"
#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::runtime {
namespace {

namespace fs = std::filesystem;

// A directory per process: the suite runs each test in its own process, several at once, and
// two tests writing one neg.yaml read each other's.
fs::path temp_dir() {
  const fs::path d = fs::path(::testing::TempDir()) / ("gnnav_maps_ros_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A 4 x 3 map: the bottom-left pixel black, the top-right nearly white, the rest 205 (the grey
// map_server writes for unknown).
fs::path write_tiny_map(const std::string& stem, const std::string& negate) {
  const fs::path dir = temp_dir();
  cv::Mat img(3, 4, CV_8UC1, cv::Scalar(205));
  img.at<unsigned char>(2, 0) = 0;    // image row 2 = bottom = grid row 0
  img.at<unsigned char>(0, 3) = 254;  // image row 0 = top = grid row 2
  EXPECT_TRUE(cv::imwrite((dir / (stem + ".pgm")).string(), img));
  std::ofstream(dir / (stem + ".yaml")) << "# written by the test\n"
                                        << "image: " << stem << ".pgm\n"
                                        << "resolution: 0.05\n"
                                        << "origin: [-1.0, 2.0, 0.0]\n"
                                        << "negate: " << negate << "\n"
                                        << "occupied_thresh: 0.65\n"
                                        << "free_thresh: 0.196  # map_server default\n";
  return dir / (stem + ".yaml");
}

TEST(RosMapTest, LoadsGeometryAndCells) {
  const OccupancyGrid g = load_ros_map(write_tiny_map("tiny", "0"));
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 3);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(g.origin_x(), -1.0);
  EXPECT_DOUBLE_EQ(g.origin_z(), 2.0);  // ROS y
  EXPECT_EQ(g.at({0, 0}), CellState::kOccupied);
  EXPECT_EQ(g.world_to_cell(-1.0 + 0.025, 2.0 + 0.025), (Cell{0, 0}));  // the origin pixel
  EXPECT_EQ(g.at({3, 2}), CellState::kFree);
  EXPECT_EQ(g.at({1, 1}), CellState::kUnknown);
  EXPECT_EQ(g.count(CellState::kUnknown), 10u);
}

// Any YAML layout map_server (yaml-cpp) accepts: a block list, a flow map, quotes, a document marker.
TEST(RosMapTest, ReadsTheYamlLayoutsMapServerReads) {
  write_tiny_map("layouts", "0");
  const fs::path dir = temp_dir();
  const std::vector<std::string> texts = {
      "---\nimage: \"layouts.pgm\"\nresolution: 0.05\norigin:\n  - -1.0\n  - 2.0\n  - 0.0\nnegate: 0\n",
      "{image: layouts.pgm, resolution: 0.05, origin: [-1.0, 2.0, 0.0], negate: 0, mode: trinary}\n",
      "image: 'layouts.pgm'   # the picture\nresolution:   0.05\norigin: [ -1.0,  2.0,  0.0 ]\noccupied_thresh: "
      "0.65\nfree_thresh: 0.196\nnegate: false\n"};
  for (size_t i = 0; i < texts.size(); ++i) {
    const fs::path p = dir / ("layout" + std::to_string(i) + ".yaml");
    std::ofstream(p) << texts[i];
    const OccupancyGrid g = load_ros_map(p);
    EXPECT_EQ(g.width(), 4) << texts[i];
    EXPECT_DOUBLE_EQ(g.origin_x(), -1.0) << texts[i];
    EXPECT_DOUBLE_EQ(g.origin_z(), 2.0) << texts[i];
    EXPECT_EQ(g.at({0, 0}), CellState::kOccupied) << texts[i];
  }
}

TEST(RosMapTest, NegateInvertsTheMeaning) {
  const OccupancyGrid g = load_ros_map(write_tiny_map("neg", "1"));
  EXPECT_EQ(g.at({0, 0}), CellState::kFree);      // black: p = 0
  EXPECT_EQ(g.at({3, 2}), CellState::kOccupied);  // 254: p = 0.996
  EXPECT_EQ(g.at({1, 1}), CellState::kOccupied);  // 205: p = 0.80
}

void expect_yaml_error(const std::string& name, const std::string& yaml, const std::vector<std::string>& needles) {
  const fs::path dir = temp_dir();
  write_tiny_map("img", "0");  // so image: img.pgm exists
  const fs::path p = dir / name;
  std::ofstream(p) << yaml;
  try {
    load_ros_map(p);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
  }
}

TEST(RosMapTest, MalformedYamlNamesTheLine) {
  expect_yaml_error("nores.yaml", "image: img.pgm\norigin: [0, 0, 0]\nnegate: 0\n", {"line 3", "resolution"});
  expect_yaml_error("badnum.yaml", "image: img.pgm\nresolution: 0.0x5\norigin: [0, 0, 0]\n",
                    {"line 2", "resolution", "0.0x5"});
  expect_yaml_error("badorigin.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0, zero, 0]\n", {"line 3", "origin"});
  expect_yaml_error("shortorigin.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0, 0]\n", {"line 3", "3 numbers"});
  expect_yaml_error("yaw.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n", {"line 3", "yaw"});
  // YAML reads "resolution 0.05" as the rest of the image's name, so resolution is missing.
  expect_yaml_error("noval.yaml", "image: img.pgm\nresolution 0.05\n", {"line 2", "resolution"});
  expect_yaml_error("dup.yaml", "image: img.pgm\nresolution: 0.05\nresolution: 0.1\norigin: [0,0,0]\n",
                    {"line 3", "duplicate", "line 2"});
  expect_yaml_error("neg.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0,0,0]\nnegate: maybe\n",
                    {"line 4", "negate"});
  expect_yaml_error("noimg.yaml", "image: nothere.pgm\nresolution: 0.05\norigin: [0,0,0]\n",
                    {"line 1", "does not exist"});
  expect_yaml_error("notyaml.yaml", "image: img.pgm\nresolution: [0.05\n", {"line 3", "not YAML"});
  expect_yaml_error("list.yaml", "- image: img.pgm\n", {"line 1", "key: value"});
  expect_yaml_error("nested.yaml", "image: img.pgm\nresolution: {x: 1}\norigin: [0,0,0]\n", {"line 2", "resolution"});
  expect_yaml_error("thresh.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0,0,0]\nfree_thresh: 0.9\n",
                    {"line 4", "free_thresh"});
  EXPECT_THROW(load_ros_map(temp_dir() / "absent.yaml"), Error);
}

TEST(GridPictureTest, WritesAPngSeenFromAbove) {
  OccupancyGrid g(0, 0, 0.25, 3, 2, CellState::kFree);
  g.set({0, 0}, CellState::kOccupied);
  g.set({2, 1}, CellState::kUnknown);
  const fs::path p = temp_dir() / "grid.png";
  GridPictureOptions o;
  o.pixels_per_cell = 2;
  write_grid_png(p, g, {{1, 0}}, {{1, 1}, {7, 7}}, o);
  const cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 6);
  EXPECT_EQ(img.rows, 4);
  // Grid row 0 is the bottom of the picture.
  EXPECT_EQ(img.at<cv::Vec3b>(3, 0), cv::Vec3b(0, 0, 0));        // occupied (0, 0)
  EXPECT_EQ(img.at<cv::Vec3b>(3, 2), cv::Vec3b(255, 80, 0));     // path (1, 0), blue (BGR)
  EXPECT_EQ(img.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 255));      // marked (1, 1), red
  EXPECT_EQ(img.at<cv::Vec3b>(0, 4), cv::Vec3b(128, 128, 128));  // unknown (2, 1)
  EXPECT_EQ(img.at<cv::Vec3b>(3, 4), cv::Vec3b(255, 255, 255));  // free (2, 0)
  EXPECT_THROW(write_grid_png(temp_dir() / "no_such_dir" / "x.png", g), Error);
}

}  // namespace
}  // namespace gnnav::runtime
