#include "gnnav/eval/task_execution.h"

#include <map>
#include <optional>

#include "gnnav/eval/thor_tasks.h"
#include "gnnav/runtime/link_predictor.h"
#include "gnnav/runtime/pddl_state.h"
#include "gnnav/runtime/task_planner.h"
#include "gnnav/sim/known_map.h"

namespace gnnav::eval {
namespace {

// How far from the robot's cell centre it can handle an object: the Stretch RE2 reaches 0.87 m
// beyond its 0.33 m base radius (runtime_robot reads both from the URDF).
constexpr double kReach_m = 1.25;
constexpr int kMaxReplans = 8;

// What a search step uses besides the world.
struct TaskSearchInputs {
  const runtime::RuntimeModel& model;
  const sim::CategoryOf& categories;
  uint64_t seed;
  const TaskExecutionOptions& options;
};

// The floorplan's state as the robot changes it. What holds is the household domain's facts (what
// is seen, open, on, held, inside or in what, where the robot is), and each plan step's
// precondition and effects are the domain's action, grounded on the step's arguments. Beyond the
// PDDL the simulator keeps the geometry: where the objects and the robot are, the drive of a goto,
// the arm's reach, and the searches that find what the robot has not seen.
class TaskSim {
 public:
  enum class Result {
    kDone,     // the step's preconditions held and it was carried out
    kReplan,   // a search found its object: plan again from what the robot knows now
    kLost,     // a search or a drive failed: navigation failed
    kRefused,  // the step's preconditions do not hold in the scene
  };

  TaskSim(const sim::SearchWorld& w, const runtime::Pose& start, const TaskSearchInputs& search, TaskOutcome& record)
      : w_(w), search_(search), record_(record), pose_(start), user_xz_(w.grid().cell_center(start.cell)) {
    base_ = thor_task_objects(w.scene(), false, &index_);
    for (size_t k = 0; k < base_.size(); ++k) {
      name_of_[index_[k]] = base_[k].name;
      scene_of_[base_[k].name] = index_[k];
    }
    xz_.resize(w.scene().objects.size());
    for (size_t i = 0; i < xz_.size(); ++i) xz_[i] = w.xz(static_cast<int>(i));
    add_initial_facts();
  }

  // What the robot knows now, as the household planner's objects.
  std::vector<runtime::TaskObject> known() const;
  // The object the robot stands at, for the next problem; "" while it is at its start place.
  std::string robot_at() const {
    const auto at = facts_.find("robot-at");
    return at.empty() || at[0] == "start" ? "" : at[0];
  }
  Result apply(const runtime::PlanStep& step);
  // The goal holds for some object of its class (and, where it names one, some subject of its class).
  bool goal_holds(const runtime::TaskGoal& goal) const;
  void fail(const std::string& why) {
    record_.failure = why;
    record_.trace.push_back("failed: " + why);
  }

 private:
  void add_initial_facts();
  int scene_index(const std::string& name) const {
    const auto it = scene_of_.find(name);
    return it == scene_of_.end() ? -1 : it->second;
  }
  std::string name_of(int scene_index) const {
    const auto it = name_of_.find(scene_index);
    return it == name_of_.end() ? "" : it->second;
  }
  std::string class_named(const std::string& name) const;
  std::string scene_type_of(const std::string& cls) const;
  bool within_reach(const std::string& name) const;
  bool arm_reaches(const runtime::pddl::Formula& precondition) const;
  bool drive(std::array<double, 2> xz);
  void carry_out(const runtime::pddl::GroundAction& action);
  Result go_to(const runtime::pddl::GroundAction& action);
  Result search(const runtime::pddl::GroundAction& action);
  bool search_with_gnn(const std::string& type, const runtime::pddl::GroundAction& action);
  std::vector<int> likeliest_closed_containers(const std::string& type) const;
  bool open_likeliest_containers(const std::string& type, const std::string& cls,
                                 const runtime::pddl::GroundAction& action);
  void found_at(const std::string& name, const runtime::pddl::GroundAction& search);
  Result lost(const std::string& why) {
    fail(why);
    return Result::kLost;
  }

  const sim::SearchWorld& w_;
  TaskSearchInputs search_;
  TaskOutcome& record_;
  std::vector<runtime::TaskObject> base_;  // the scene's objects, as the planner names them
  std::vector<int> index_;                 // task object -> scene object
  std::map<int, std::string> name_of_;
  std::map<std::string, int> scene_of_;
  runtime::pddl::Facts facts_;
  std::vector<std::array<double, 2>> xz_;  // where each scene object is now
  runtime::Pose pose_;
  std::array<double, 2> user_xz_;  // the person stands where the robot started
};

// The true state, as facts: the scene's objects with their flags and state, each item inside the
// openable container it is in (seen or not), the robot at its start place with an empty hand, and
// the user to give things to.
void TaskSim::add_initial_facts() {
  const auto& objects = w_.scene().objects;
  for (const char* fact : {"robot-at", "seen"}) facts_.set({fact, {"start"}});
  for (const char* fact : {"seen", "user"}) facts_.set({fact, {"user"}});
  facts_.set({"hand-empty", {}});
  for (size_t k = 0; k < base_.size(); ++k) {
    const runtime::TaskObject& t = base_[k];
    auto fact = [&](bool on, const char* pred) {
      if (on) facts_.set({pred, {t.name}});
    };
    fact(t.seen, "seen");  // the fixed furniture: known_map.h
    fact(t.item, "graspable");
    for (const char* trait : runtime::household_traits(t)) facts_.set({trait, {t.name}});
    std::string inside;
    for (const auto& pid : objects[static_cast<size_t>(index_[k])].parents) {
      const int p = w_.scene().find(pid);
      if (p >= 0 && objects[static_cast<size_t>(p)].openable) inside = name_of(p);
    }
    if (!inside.empty()) facts_.set({"inside", {t.name, inside}});
    fact(t.item && inside.empty(), "loose");
  }
}

std::vector<runtime::TaskObject> TaskSim::known() const {
  std::vector<runtime::TaskObject> known = base_;
  for (auto& t : known) {
    t.seen = facts_.holds({"seen", {t.name}});
    t.open = facts_.holds({"open", {t.name}});
    t.is_on = facts_.holds({"is-on", {t.name}});
    t.held = facts_.holds({"holding", {t.name}});
    const auto inside = facts_.find("inside", {t.name});
    t.inside = t.seen && !inside.empty() ? inside[0] : "";
    const auto in = facts_.find("in", {t.name});
    t.in = in.empty() ? "" : in[0];
  }
  return known;
}

// The class of a planned object (its name is the class when it is one the scene did not show).
std::string TaskSim::class_named(const std::string& name) const {
  for (const auto& t : base_)
    if (t.name == name) return t.type;
  return name;
}

// The scene's type of a class ("sink" -> "SinkBasin"), or "" when the scene has none of it.
std::string TaskSim::scene_type_of(const std::string& cls) const {
  for (size_t k = 0; k < base_.size(); ++k)
    if (base_[k].type == cls) return w_.scene().objects[static_cast<size_t>(index_[k])].type;
  return "";
}

bool TaskSim::within_reach(const std::string& name) const {
  if (name == "user") return w_.distance(pose_, user_xz_) <= kReach_m;
  const int i = scene_index(name);
  if (i < 0) return false;
  const auto& p = facts_.holds({"holding", {name}}) ? w_.grid().cell_center(pose_.cell) : xz_[static_cast<size_t>(i)];
  return w_.distance(pose_, p) <= kReach_m;
}

// The PDDL has the robot at what it drove to; to handle it, the arm must also reach it from where
// the drive ended.
bool TaskSim::arm_reaches(const runtime::pddl::Formula& f) const {
  using Kind = runtime::pddl::Formula::Kind;
  if (f.kind == Kind::kAtom) return f.atom.predicate != "robot-at" || within_reach(f.atom.args[0]);
  if (f.kind != Kind::kAnd) return true;
  for (const auto& c : f.children)
    if (!arm_reaches(c)) return false;
  return true;
}

// Drives to a viewpoint of a point; false if there is none.
bool TaskSim::drive(std::array<double, 2> xz) {
  std::vector<runtime::Action> actions;
  if (w_.distance(pose_, xz) <= kReach_m && w_.line_of_sight(pose_.cell, w_.grid().world_to_cell(xz[0], xz[1])))
    return true;
  // A viewpoint within 1.0 m, or, for fixtures set back behind a counter, within reach.
  if (!plan_to_view(w_, pose_, xz, 1.0, actions) && !plan_to_view(w_, pose_, xz, kReach_m, actions)) return false;
  for (auto a : actions) pose_ = w_.step(pose_, a), ++record_.steps;
  return true;
}

// The action's effects, and where a put leaves the item: on the receptacle.
void TaskSim::carry_out(const runtime::pddl::GroundAction& action) {
  facts_.apply(action);
  for (const auto& a : action.add)
    if (a.predicate == "in")
      xz_[static_cast<size_t>(scene_index(a.args[0]))] = xz_[static_cast<size_t>(scene_index(a.args[1]))];
}

TaskSim::Result TaskSim::apply(const runtime::PlanStep& step) {
  record_.trace.push_back(step.str());
  const runtime::pddl::GroundAction action =
      runtime::pddl::ground_action(runtime::household_domain(), step.action, step.args);
  const bool moves = step.action == "search" || step.action == "goto";
  if (!facts_.holds(action.precondition) || (!moves && !arm_reaches(action.precondition))) {
    fail(step.str() + ": its preconditions do not hold in the scene");
    return Result::kRefused;
  }
  if (step.action == "search") return search(action);
  if (step.action == "goto") return go_to(action);
  carry_out(action);
  return Result::kDone;
}

TaskSim::Result TaskSim::go_to(const runtime::pddl::GroundAction& action) {
  const std::string& to = action.args[1];
  const int t = to == "user" ? -2 : scene_index(to);
  if (t == -1 || !drive(t == -2 ? user_xz_ : xz_[static_cast<size_t>(t)])) return lost("cannot reach the " + to);
  facts_.apply(action);
  return Result::kDone;
}

// A search for the class of the planned object; what it finds (which may be another object of
// the class) is where the robot stands and what it has seen, so the plan goes on from a new one.
TaskSim::Result TaskSim::search(const runtime::pddl::GroundAction& action) {
  ++record_.searches;
  const std::string cls = class_named(action.args[1]);
  const std::string type = scene_type_of(cls);
  const bool searchable = !type.empty() && search_.categories.count(type) && search_.categories.at(type) >= 0;
  bool found = searchable && search_with_gnn(type, action);
  if (!found && search_.options.open_containers && searchable) found = open_likeliest_containers(type, cls, action);
  return found ? Result::kReplan : lost("did not find the " + cls);
}

// The search's effects on what it found instead of the planned object.
void TaskSim::found_at(const std::string& name, const runtime::pddl::GroundAction& search) {
  facts_.apply(runtime::pddl::ground_action(runtime::household_domain(), search.name, {search.args[0], name}));
}

// A GNN-Nav search episode (ideal detection); found, the robot is at an object of the type within reach.
bool TaskSim::search_with_gnn(const std::string& type, const runtime::pddl::GroundAction& action) {
  const runtime::DetectorProfile params;
  sim::DetectorSimulator detector(w_, params, true);
  PriorInputs in;
  in.world = &w_;
  in.target = type;
  in.categories = &search_.categories;
  in.seed = search_.seed;
  in.start = pose_.cell;
  in.model = &search_.model;
  runtime::SearcherOptions so;
  so.max_steps = search_.options.search_steps;
  const auto agent = make_searcher_agent("gnn", in, so, sim::told_rates(params, w_.room_type(), type, true));
  sim::Episode e;
  e.scene = w_.scene().name;
  e.target = type;
  e.start = pose_;
  e.seed = search_.seed;
  const auto r = sim::run_episode(w_, e, *agent, detector, search_.options.search_steps);
  record_.steps += r.steps;
  pose_ = r.final_pose;
  if (!r.success) return false;
  const auto& objects = w_.scene().objects;
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].type == type && !w_.hidden(static_cast<int>(i)) && w_.distance(pose_, xz_[i]) <= kReach_m) {
      found_at(name_of(static_cast<int>(i)), action);
      return true;
    }
  return false;
}

// The closed containers (scene indices) the model ranks likeliest to hold the type, best first.
std::vector<int> TaskSim::likeliest_closed_containers(const std::string& type) const {
  const auto& objects = w_.scene().objects;
  runtime::SceneGraph graph;
  std::vector<int> scene_of;
  std::vector<int> candidates;
  for (size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i].openable || facts_.holds({"open", {name_of(static_cast<int>(i))}}) ||
        !sim::is_stationary(objects[i]))
      continue;
    runtime::SceneObject so;
    so.label = objects[i].type;
    so.category = search_.categories.count(objects[i].type) ? search_.categories.at(objects[i].type) : -1;
    so.position = objects[i].position;
    so.stationary = true;
    candidates.push_back(graph.add(so));
    scene_of.push_back(static_cast<int>(i));
  }
  if (candidates.empty()) return {};
  runtime::LinkPredictor predictor(search_.model);
  std::vector<int> out;
  for (const auto& r : predictor.rank(graph, search_.categories.at(type), candidates))
    out.push_back(scene_of[static_cast<size_t>(r.object)]);
  return out;
}

// Opens the likeliest closed containers (at most `containers_to_open`) and looks in; found, the
// robot is at the container.
bool TaskSim::open_likeliest_containers(const std::string& type, const std::string& cls,
                                        const runtime::pddl::GroundAction& action) {
  const auto& objects = w_.scene().objects;
  const std::vector<int> ranked = likeliest_closed_containers(type);
  for (size_t r = 0; r < ranked.size() && r < static_cast<size_t>(search_.options.containers_to_open); ++r) {
    const int c = ranked[r];
    if (!drive(xz_[static_cast<size_t>(c)])) continue;
    const std::string container = name_of(c);
    facts_.apply(runtime::pddl::ground_action(runtime::household_domain(), "open", {container}));
    record_.trace.push_back("(open " + objects[static_cast<size_t>(c)].type + ") looking for " + cls);
    bool found = false;
    for (size_t i = 0; i < objects.size(); ++i) {
      const std::string item = name_of(static_cast<int>(i));
      if (objects[i].type == type && facts_.holds({"inside", {item, container}}))
        facts_.set({"seen", {item}}), found = true;
    }
    if (found) {
      found_at(container, action);
      return true;
    }
  }
  return false;
}

bool TaskSim::goal_holds(const runtime::TaskGoal& goal) const {
  std::vector<std::string> subjects;
  for (const auto& t : base_)
    if (t.type == goal.subject) subjects.push_back(t.name);
  if (subjects.empty()) subjects.push_back("");  // a goal with no subject object: "hand", "unknown"
  for (const auto& x : base_) {
    if (x.type != goal.object) continue;
    for (const auto& y : subjects) {
      const auto atom = runtime::household_goal_atom(goal, x.name, y);
      if (atom && facts_.holds(*atom)) return true;
    }
  }
  return false;
}

// The shortest plan from what the robot knows now, or nullopt with the failure recorded.
std::optional<runtime::TaskPlan> plan_from_here(TaskSim& sim, const runtime::TaskGoal& goal) {
  std::string why;
  const auto problem = runtime::household_problem(sim.known(), goal, &why, sim.robot_at());
  if (!problem) {
    sim.fail("no problem: " + why);
    return std::nullopt;
  }
  auto plan = runtime::plan_task(runtime::household_domain(), *problem);
  if (!plan.found()) {
    sim.fail(plan.reason);
    return std::nullopt;
  }
  return plan;
}

}  // namespace

TaskOutcome execute_instruction(const sim::SearchWorld& w, const runtime::RuntimeModel& model,
                                const sim::CategoryOf& categories, runtime::GoalParser& parser,
                                const std::string& instruction, const runtime::TaskGoal& intended,
                                const runtime::Pose& start, uint64_t seed, const TaskExecutionOptions& o) {
  TaskOutcome out;
  const runtime::Goal parsed = parser.parse(instruction);
  out.goal = parsed.sgl();
  out.parsed =
      parsed.action == intended.action && parsed.object == intended.object && parsed.subject == intended.subject;
  TaskSim sim(w, start, {model, categories, seed, o}, out);
  const runtime::TaskGoal goal{parsed.action, parsed.object, parsed.subject};
  bool nav_ok = true;
  for (int replan = 0; replan < kMaxReplans; ++replan) {
    const auto plan = plan_from_here(sim, goal);
    if (!plan) break;
    TaskSim::Result r = TaskSim::Result::kDone;
    for (const auto& step : plan->steps)
      if ((r = sim.apply(step)) != TaskSim::Result::kDone) break;
    nav_ok = r != TaskSim::Result::kLost;
    if (r != TaskSim::Result::kReplan) break;
  }
  out.nav_success = nav_ok;
  // Execution: the intended goal holds in the simulated state.
  out.exe_success = sim.goal_holds(intended);
  return out;
}

}  // namespace gnnav::eval
