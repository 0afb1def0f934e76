#pragma once
// ROS map_server maps in, pictures out: the optional OpenCV part of the map component
// (gnnav::runtime_maps). OpenCV stays out of this header, so users see only the grid types.
#include <filesystem>
#include <vector>

#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::runtime {

// Loads a ROS map_server map: a YAML file such as
//   image: room.pgm            # relative to the YAML file's directory, or absolute
//   resolution: 0.05           # metres per pixel
//   origin: [-10.0, -5.0, 0.0] # world pose (x, y, yaw) of the image's lower-left pixel
//   negate: 0                  # 0/1 or false/true; default 0
//   occupied_thresh: 0.65      # default 0.65
//   free_thresh: 0.196         # default 0.196
//   mode: trinary              # optional; trinary and scale read the same here, raw is refused
// Each pixel value v (grayscale, 0..255) gives p = (255 - v) / 255, or v / 255 with negate;
// p > occupied_thresh is occupied, p < free_thresh free, anything between unknown. The image's
// bottom row is grid row 0 (ROS: the image's lower-left pixel is at the origin), and ROS's
// (x, y) become the grid's (x, z). Only a flat subset of YAML is read, one "key: value" per
// line with # comments; unknown keys are ignored so newer map_server fields do not break old
// robots. A non-zero origin yaw is refused (the grid is axis-aligned). Throws gnnav::Error
// naming the file and line for a bad line, a bad or duplicate value, a missing key or an
// unreadable image.
OccupancyGrid load_ros_map(const std::filesystem::path& yaml_path);

struct GridPictureOptions {
  // Each cell becomes a square of this many pixels; 4 keeps a 0.25 m THOR grid readable.
  int pixels_per_cell = 4;
};

// Writes the grid as a colour PNG seen from above (x right, z up): free white, occupied black,
// unknown grey, `path` cells blue, `marked` cells (goals, objects) red, drawn over the path.
// Cells outside the grid are skipped. The file appears atomically (temporary file + rename).
// Throws gnnav::Error if encoding or writing fails.
void write_grid_png(const std::filesystem::path& path, const OccupancyGrid& grid,
                    const std::vector<Cell>& path_cells = {}, const std::vector<Cell>& marked = {},
                    const GridPictureOptions& options = {});

}  // namespace gnnav::runtime
