#pragma once
// The searcher's map of a home for one target: where the robot can stand, what blocks its
// camera, the areas where the target may lie, and the poses that see each area.
//
// Areas. Every known object (furniture, fixtures) is an area. Where a target lies on it is
// sampled by points on the floor plane:
//   - low furniture (its box top below the camera: counters, tables, beds, sofas, dressers):
//     the centres of the grid cells under its top, the whole surface where things rest;
//   - tall furniture (its box rises through the camera's height: shelving units, fridges, tall
//     cabinets): the cells along the edge of its footprint, the faces a camera can look into
//     (the cells inside are hidden behind them, in the simulator and in a real room);
//   - a box too small to cover a cell centre, or no box: the object's centre alone.
// At most `max_surface_points` per area, evenly spread.
//
// Sight. A cell blocks sight when a known object's box rises through the camera height
// (view_geometry.h), plus any cells the caller marks (walls on a robot's map). It is the
// robot's own model of what hides what, built from what it knows, not the world's truth.
//
// Viewpoints. For each area, every free cell within the detector's range (plus
// `view_margin_m`) of one of its points is a candidate; of its 8 headings the one that sees the
// most (the sum of the detection chances of its points in view, detector_profile.h) is kept.
// The searcher scores these by what they still may find and what they cost (searcher.h).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/runtime/detector_profile.h"
#include "gnnav/runtime/scene_graph.h"
#include "gnnav/runtime/view_geometry.h"

namespace gnnav::runtime {

// A piece of furniture or a fixture the robot knows before it searches.
struct KnownObject {
  std::string label;                                   // as the map names it
  int32_t category = -1;                               // model vocabulary index; -1 when it does not map
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // metres, world frame (x, z on the floor, y up)
  std::optional<Box3> box;                             // its axis-aligned box, when the map has one
  std::string key;                                     // the map's stable name (home_memory.h); may be empty
  int parent = -1;                                     // index of the known object it stands in or on
  std::string room;                                    // the room it stands in ("kitchen"); empty when unnamed
};

struct SearchMapOptions {
  double camera_height_m = 1.5;  // boxes rising through this height block sight
  double fov_deg = 90;           // the camera's horizontal field of view
  double view_margin_m = 1.0;    // viewpoints up to the detector's range plus this
  int max_surface_points = 24;   // per area
  void validate() const;         // throws gnnav::Error naming the option
};

// One viewpoint of an area: a pose and what it sees there.
struct AreaViewpoint {
  Pose pose;
  std::vector<uint8_t> points;  // indices of the area's points in view
  std::vector<float> chance;    // the detection chance of each (the fan-far rate at its distance)
};

struct SearchArea {
  std::vector<std::array<double, 2>> points;  // where the target may lie on it (x, z)
  std::vector<AreaViewpoint> viewpoints;      // by cell, row-major
  FloorBox box;
};

class SearchMap {
 public:
  // `free`: where the robot may stand (the planner's grid). `extra_blocking`: cells that block
  // sight beyond the known boxes (one flag per cell, or empty). `target`: the detector's rates
  // for the target class. Throws gnnav::Error for bad options or a mis-sized blocking layer.
  SearchMap(OccupancyGrid free, std::vector<KnownObject> known, const DetectorRates& target,
            const SearchMapOptions& options = {}, std::vector<char> extra_blocking = {});

  const ViewGeometry& view() const { return view_; }
  const OccupancyGrid& grid() const { return view_.grid(); }
  const std::vector<KnownObject>& known() const { return known_; }
  const std::vector<SearchArea>& areas() const { return areas_; }  // one per known object, in order
  const DetectorRates& target_rates() const { return rates_; }
  const SearchMapOptions& options() const { return options_; }
  // The area of an object found during the search (no box: a cell around its centre).
  SearchArea area_for(const Eigen::Vector3f& position, const std::optional<Box3>& box) const;
  // The floor area (m^2) a target could lie in: the grid's free cells and the known footprints.
  double searchable_area_m2() const { return searchable_m2_; }

 private:
  SearchMapOptions options_;
  DetectorRates rates_;
  std::vector<KnownObject> known_;
  ViewGeometry view_;
  std::vector<SearchArea> areas_;
  double searchable_m2_ = 0;
};

// The box of a known object on the floor plane (a 0.25 m square at its centre without a box).
FloorBox floor_box(const Eigen::Vector3f& position, const std::optional<Box3>& box);

}  // namespace gnnav::runtime
