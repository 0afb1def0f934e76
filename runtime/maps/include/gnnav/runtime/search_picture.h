#pragma once
// A picture of one search, like the paper's Fig. 4: the grid map seen from above, the known
// objects (labelled), the ranked candidates coloured by their probability with their rank, the
// path the robot drove, the areas it visited in order, and where the target really was.
// Part of gnnav::runtime_maps (OpenCV stays out of this header).
#include <filesystem>
#include <string>
#include <vector>

#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::runtime {

struct SearchPicture {
  struct Object {
    Cell cell;
    std::string label;
    double probability = -1;  // the first ranking's P(target next to it); < 0: not a candidate
    int rank = 0;             // 1 = best in the first ranking; 0: not ranked
    int visit = 0;            // 1 = visited first; 0: not visited
  };
  // A room of a home: its cells (first and last column and row) outlined and labelled; what
  // is not free inside is drawn as furniture, lighter than the walls between rooms.
  struct Region {
    std::string label;  // e.g. "bedroom 0.62": the room and the prior's share of it
    Cell first, last;
  };
  std::string title;            // drawn above the map
  std::vector<Region> regions;  // a home's rooms; empty for one room
  std::vector<Object> objects;  // the known objects
  std::vector<Cell> path;       // cells driven, in order (the first is the start)
  std::vector<Cell> targets;    // where the target objects are
  int labelled_ranks = 5;       // label the best this many candidates by name
  int labelled_visits = 8;      // number the first this many visited areas
  int pixels_per_cell = 20;     // 20 px per 0.25 m cell: a THOR kitchen is a few hundred px
};

// Writes the picture as a PNG, atomically. Throws gnnav::Error if the grid is empty, the
// picture would be too large, or encoding or writing fails.
void write_search_png(const std::filesystem::path& path, const OccupancyGrid& grid, const SearchPicture& picture);

}  // namespace gnnav::runtime
