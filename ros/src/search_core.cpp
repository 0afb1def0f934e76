#include "search_core.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "gnnav/common/error.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/home_memory_file.h"
#include "gnnav/runtime/labelled_model.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/search_session.h"
#include "gnnav/runtime/searcher_setup.h"

namespace gnnav::ros_node {
namespace {

Eigen::Vector3f to_gnnav(const Point3& p) {
  return {static_cast<float>(p.x), static_cast<float>(p.z), static_cast<float>(p.y)};
}
Point3 to_ros(const Eigen::Vector3f& v) { return {v.x(), v.z(), v.y()}; }

// A gnnav heading k (grid_planner.h: counter-clockwise on the floor drawn x right, z up) is ROS
// yaw 45k degrees.
int heading_of(double yaw) {
  const int k = static_cast<int>(std::lround(yaw / (std::numbers::pi / 4)));
  return (k % 8 + 8) % 8;
}

runtime::CellState cell_state(int v) {
  if (v < 0) return runtime::CellState::kUnknown;
  if (v >= 65) return runtime::CellState::kOccupied;
  return v <= 19 ? runtime::CellState::kFree : runtime::CellState::kUnknown;
}

}  // namespace

struct SearchCore::Impl {
  static runtime::LabelMapperOptions mapper_options() {
    runtime::LabelMapperOptions lo;
    lo.ai2thor_aliases =
        true;  // AI2-THOR 5.0 type names (DiningTable, SideTable, ...), as detectors trained there say them
    return lo;
  }
  explicit Impl(const CoreOptions& o)
      : options(o),
        labelled(o.model, o.vectors, mapper_options()),
        model(labelled.model()),
        mapper(&labelled.mapper()) {
    for (const auto& [name, value] : o.searcher) runtime::set_searcher_option(searcher_options, name, value);
    if (!o.detector_profile.empty()) profile = runtime::DetectorProfile::load(o.detector_profile);
  }
  runtime::Pose pose_of(const Goal& robot) const {
    const runtime::Cell c = grid->world_to_cell(robot.x, robot.y);
    if (!grid->contains(c)) throw Error("the robot's pose is outside the map");
    return {c, heading_of(robot.yaw)};
  }
  Goal goal_of(const runtime::Pose& p) const {
    const auto xz = grid->cell_center(p.cell);
    return {xz[0], xz[1], p.heading * std::numbers::pi / 4};
  }
  void load_memory(const std::string& target, double day);

  CoreOptions options;
  runtime::SearcherOptions searcher_options;
  runtime::DetectorProfile profile;
  runtime::LabelledModel labelled;
  const runtime::RuntimeModel& model;
  const runtime::LabelMapper* mapper;
  std::optional<runtime::OccupancyGrid> grid;
  std::vector<runtime::KnownObject> known;
  std::unique_ptr<runtime::Searcher> searcher;
  std::optional<runtime::HomeMemory> memory;
  Decision decision;
  std::string area_label, memory_warning;
  bool over = true;
};

SearchCore::SearchCore(const CoreOptions& options) : impl_(std::make_unique<Impl>(options)) {
  if (!(options.inflate_m >= 0 && options.inflate_m < 5)) throw Error("inflate_m: expected metres in [0, 5)");
}
SearchCore::~SearchCore() = default;

std::vector<std::string> SearchCore::option_names() {
  std::vector<std::string> out;
  for (const auto& o : runtime::searcher_option_table()) out.emplace_back(o.name);
  return out;
}

void SearchCore::set_map(const GridMessage& m) {
  if (m.width <= 0 || m.height <= 0) throw Error("map: empty (width or height 0)");
  if (m.data.size() != static_cast<size_t>(m.width) * static_cast<size_t>(m.height))
    throw Error("map: data holds " + std::to_string(m.data.size()) + " cells, width x height is " +
                std::to_string(static_cast<size_t>(m.width) * static_cast<size_t>(m.height)));
  if (std::abs(m.origin_yaw) > 1e-6)
    throw Error("map: a rotated origin is not supported (rows must run along the map frame's y)");
  runtime::OccupancyGrid g(m.origin_x, m.origin_y, m.resolution, m.width, m.height);
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c)
      g.set({c, r}, cell_state(m.data[static_cast<size_t>(r) * static_cast<size_t>(m.width) + static_cast<size_t>(c)]));
  impl_->grid = impl_->options.inflate_m > 0 ? g.inflate(impl_->options.inflate_m) : std::move(g);
}

bool SearchCore::has_map() const { return impl_->grid.has_value(); }

void SearchCore::set_known(const std::vector<SeenObject>& objects) {
  std::vector<runtime::KnownObject> known;
  for (const auto& o : objects) {
    runtime::KnownObject k;
    k.label = o.label;
    k.category = impl_->mapper->map(o.label).category;
    k.position = to_gnnav(o.position);
    k.key = o.key;
    if (o.box) k.box = runtime::Box3{to_gnnav(o.box->first), to_gnnav(o.box->second)};
    known.push_back(std::move(k));
  }
  impl_->known = std::move(known);
}

int SearchCore::known_count() const { return static_cast<int>(impl_->known.size()); }

std::string SearchCore::start(const std::string& target, int max_steps, double day) {
  Impl& s = *impl_;
  const runtime::LabelMapping m = s.mapper->map_target(target);  // the object to find: WordNet relatives too
  if (m.category < 0) throw Error("the target \"" + target + "\" does not map onto the model's vocabulary");
  if (!s.grid) throw Error("no map yet (nav_msgs/OccupancyGrid on map)");
  if (s.known.empty()) throw Error("no known objects yet (visualization_msgs/MarkerArray on ~known_objects)");
  runtime::SearcherOptions o = s.searcher_options;
  if (max_steps > 0) o.max_steps = max_steps;
  const runtime::DetectorRates rates = s.profile.get(s.options.room_type, target);
  auto map = std::make_shared<const runtime::SearchMap>(*s.grid, s.known, rates, o.map);
  s.searcher = runtime::make_model_searcher(s.model, std::move(map), m.category, target, o);
  s.over = false;
  s.area_label.clear();
  s.decision = {};
  s.load_memory(target, day);
  return m.category_name;
}

void SearchCore::cancel() { impl_->over = true; }

// Read again at each start (another process may have written it); refused when corrupt or of
// another home, and then the search goes on with the prior alone.
void SearchCore::Impl::load_memory(const std::string& target, double day) {
  memory.reset();
  memory_warning.clear();
  if (options.memory.empty()) return;
  const uint64_t home = runtime::home_fingerprint(runtime::known_scene(known));
  try {
    memory = std::filesystem::exists(options.memory) ? runtime::load_home_memory(options.memory, home)
                                                     : runtime::HomeMemory(home);
  } catch (const Error& e) {
    memory_warning = std::string(e.what()) + "; searching with the prior alone";
    return;
  }
  searcher->use_memory(*memory, target, day);
}

std::optional<Goal> SearchCore::step(const Goal& robot, const std::vector<SeenObject>& seen) {
  Impl& s = *impl_;
  if (!s.searcher || s.over) return std::nullopt;
  const runtime::Pose pose = s.pose_of(robot);
  std::vector<runtime::Detection> ds;
  for (const auto& o : seen) {
    runtime::Detection d;
    d.label = o.label;
    d.category = s.mapper->map(o.label).category;
    d.position = to_gnnav(o.position);
    d.stationary = o.stationary;
    ds.push_back(d);
  }
  const runtime::SearchDecision d = s.searcher->step(pose, ds);
  s.decision = {runtime::phase_name(d.phase), d.action ? runtime::action_name(*d.action) : "", d.confidence};
  if (d.area >= 0 && static_cast<size_t>(d.area) < s.known.size())
    s.area_label = s.known[static_cast<size_t>(d.area)].label;
  if (!d.action) {
    s.over = true;
    return std::nullopt;
  }
  return s.goal_of(d.goal == pose ? d.next : d.goal);
}

std::string SearchCore::save_memory() {
  Impl& s = *impl_;
  if (!s.memory || !s.searcher) return "";
  try {
    s.memory->add(s.searcher->memory_records());
    runtime::save_home_memory(*s.memory, s.options.memory);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool SearchCore::searching() const { return impl_->searcher && !impl_->over; }
bool SearchCore::found() const { return impl_->searcher && impl_->searcher->found(); }
bool SearchCore::done() const { return impl_->searcher && impl_->over; }
int SearchCore::steps() const { return impl_->searcher ? impl_->searcher->steps() : 0; }
std::string SearchCore::area_label() const { return impl_->area_label; }
Decision SearchCore::decision() const { return impl_->decision; }
bool SearchCore::memory_used() const { return impl_->memory.has_value(); }
std::string SearchCore::memory_warning() const { return impl_->memory_warning; }

std::vector<AreaView> SearchCore::areas() const {
  std::vector<AreaView> out;
  if (!impl_->searcher) return out;
  const auto& known = impl_->known;
  auto label = [&](int id) {
    return id >= 0 && static_cast<size_t>(id) < known.size() ? known[static_cast<size_t>(id)].label
                                                             : std::string("(seen)");
  };
  auto where = [&](int id) {
    return id >= 0 && static_cast<size_t>(id) < known.size() ? to_ros(known[static_cast<size_t>(id)].position)
                                                             : Point3{};
  };
  for (const auto& r : impl_->searcher->ranking()) {
    AreaView a{label(r.object), where(r.object), r.share, {}};
    for (const auto& n : r.because) a.because.emplace_back(label(n.object), n.weight);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace gnnav::ros_node
