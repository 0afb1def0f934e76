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
        mapper(&labelled.mapper()) {}
  runtime::Pose pose_of(const Goal& robot) const {
    const runtime::Cell c = grid->world_to_cell(robot.x, robot.y);
    if (!grid->contains(c)) throw Error("the robot's pose is outside the map");
    return {c, heading_of(robot.yaw)};
  }
  void load_memory(const std::string& target, double day);

  CoreOptions options;
  runtime::LabelledModel labelled;
  const runtime::RuntimeModel& model;
  const runtime::LabelMapper* mapper;
  std::optional<runtime::OccupancyGrid> grid;
  runtime::SceneGraph known;
  std::unique_ptr<runtime::SearchSession> session;
  std::optional<runtime::HomeMemory> memory;
  std::string area_label, memory_warning;
  bool over = true;
};

SearchCore::SearchCore(const CoreOptions& options) : impl_(std::make_unique<Impl>(options)) {
  if (options.max_steps <= 0) throw Error("max_steps: expected a positive number of actions");
  if (!(options.inflate_m >= 0 && options.inflate_m < 5)) throw Error("inflate_m: expected metres in [0, 5)");
}
SearchCore::~SearchCore() = default;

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
  runtime::SceneGraph known;
  for (const auto& o : objects)
    known.add({o.label, impl_->mapper->map(o.label).category, to_gnnav(o.position), std::nullopt, true, -1, o.key});
  impl_->known = std::move(known);
}

int SearchCore::known_count() const { return impl_->known.size(); }

std::string SearchCore::start(const std::string& target, int max_steps, double day) {
  Impl& s = *impl_;
  const runtime::LabelMapping m = s.mapper->map(target);
  if (m.category < 0) throw Error("the target \"" + target + "\" does not map onto the model's vocabulary");
  if (!s.grid) throw Error("no map yet (nav_msgs/OccupancyGrid on map)");
  if (s.known.size() == 0) throw Error("no known objects yet (visualization_msgs/MarkerArray on ~known_objects)");
  runtime::SearchOptions o;
  o.max_steps = max_steps > 0 ? max_steps : s.options.max_steps;
  s.session = std::make_unique<runtime::SearchSession>(s.model, s.known, m.category, o);
  s.over = false;
  s.area_label.clear();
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
  const uint64_t home = runtime::home_fingerprint(known);
  try {
    memory = std::filesystem::exists(options.memory) ? runtime::load_home_memory(options.memory, home)
                                                     : runtime::HomeMemory(home);
  } catch (const Error& e) {
    memory_warning = std::string(e.what()) + "; searching with the prior alone";
    return;
  }
  session->use_memory(*memory, target, day);
}

bool SearchCore::observe(const std::vector<SeenObject>& objects) {
  Impl& s = *impl_;
  if (!s.session || s.over) return false;
  std::vector<runtime::Detection> ds;
  for (const auto& o : objects) {
    runtime::Detection d;
    d.label = o.label;
    d.category = s.mapper->map(o.label).category;
    d.position = to_gnnav(o.position);
    d.stationary = o.stationary;
    ds.push_back(d);
  }
  if (s.session->observe(ds)) s.over = true;
  return s.session->found();
}

std::optional<Goal> SearchCore::advance(const Goal& robot) {
  Impl& s = *impl_;
  if (!s.session || s.over) return std::nullopt;
  const runtime::Pose from = s.pose_of(robot);
  const runtime::GridPlanner planner(*s.grid);
  while (!s.session->done()) {
    const auto a = s.session->next_area();
    if (!a) break;
    const Eigen::Vector3f p = s.session->scene().object(a->object).position;
    const runtime::PlanResult plan = planner.plan_to_viewpoint(from, {p.x(), p.z()});
    if (!plan.found()) continue;  // no viewpoint the robot can reach: the next area
    s.session->record_steps(static_cast<int>(plan.actions.size()));
    s.area_label = s.session->scene().object(a->object).label;
    const auto xz = s.grid->cell_center(plan.states.back().cell);
    return Goal{xz[0], xz[1], plan.states.back().heading * std::numbers::pi / 4};
  }
  s.over = true;
  return std::nullopt;
}

std::string SearchCore::save_memory() {
  Impl& s = *impl_;
  if (!s.memory || !s.session) return "";
  try {
    s.memory->add(s.session->memory_records());
    runtime::save_home_memory(*s.memory, s.options.memory);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool SearchCore::searching() const { return impl_->session && !impl_->over; }
bool SearchCore::found() const { return impl_->session && impl_->session->found(); }
bool SearchCore::done() const { return impl_->session && impl_->session->done(); }
int SearchCore::steps() const { return impl_->session ? impl_->session->steps() : 0; }
std::string SearchCore::area_label() const { return impl_->area_label; }
bool SearchCore::memory_used() const { return impl_->memory.has_value(); }
std::string SearchCore::memory_warning() const { return impl_->memory_warning; }

std::vector<AreaView> SearchCore::areas() const {
  std::vector<AreaView> out;
  if (!impl_->session) return out;
  const auto& scene = impl_->session->scene();
  for (const auto& r : impl_->session->ranking()) {
    AreaView a{scene.object(r.object).label, to_ros(scene.object(r.object).position), r.share, {}};
    for (const auto& n : r.because) a.because.emplace_back(scene.object(n.object).label, n.weight);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace gnnav::ros_node
