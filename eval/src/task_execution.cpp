#include "gnnav/eval/task_execution.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "gnnav/eval/known_map.h"
#include "gnnav/eval/thor_tasks.h"
#include "gnnav/runtime/link_predictor.h"
#include "gnnav/runtime/task_planner.h"

namespace gnnav::eval {
namespace {

// How far from the robot's cell centre it can handle an object: the Stretch RE2 reaches 0.87 m
// beyond its 0.33 m base radius (runtime_robot reads both from the URDF).
constexpr double kReach_m = 1.25;
constexpr int kMaxReplans = 8;

// The floorplan's state as the robot changes it.
struct Sim {
  std::vector<std::array<double, 2>> xz;
  std::vector<char> seen, open, on, sliced, cooked, clean, delivered;
  std::vector<int> in, inside;  // receptacle put into; openable container inside (-1: none)
  int held = -1;
  runtime::Pose pose;
  std::array<double, 2> user_xz{};
};

}  // namespace

TaskOutcome execute_instruction(const SearchWorld& w, const runtime::RuntimeModel& model, const CategoryOf& categories,
                                runtime::GoalParser& parser, const std::string& instruction,
                                const runtime::TaskGoal& intended, const runtime::Pose& start, uint64_t seed,
                                const TaskExecutionOptions& o) {
  TaskOutcome out;
  const runtime::Goal parsed = parser.parse(instruction);
  out.goal = parsed.sgl();
  out.parsed =
      parsed.action == intended.action && parsed.object == intended.object && parsed.subject == intended.subject;
  const auto& objects = w.scene().objects;
  const size_t n = objects.size();
  Sim s;
  s.pose = start;
  s.user_xz = w.grid().cell_center(start.cell);  // the person stands where the robot started
  s.xz.resize(n);
  s.seen.assign(n, 0), s.open.assign(n, 0), s.on.assign(n, 0), s.sliced.assign(n, 0), s.cooked.assign(n, 0),
      s.clean.assign(n, 0), s.delivered.assign(n, 0);
  s.in.assign(n, -1), s.inside.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    s.xz[i] = w.xz(static_cast<int>(i));
    s.seen[i] = is_stationary(objects[i]);  // what the robot knows: known_map.h
    s.open[i] = objects[i].is_open;
    s.on[i] = objects[i].is_toggled;
    for (const auto& pid : objects[i].parents) {
      const int p = w.scene().find(pid);
      if (p >= 0 && objects[static_cast<size_t>(p)].openable) s.inside[i] = p;
    }
  }
  std::vector<int> index;  // task object -> scene object
  const std::vector<runtime::TaskObject> base = thor_task_objects(w.scene(), false, &index);
  std::map<std::string, int> by_name;
  for (size_t k = 0; k < base.size(); ++k) by_name[base[k].name] = index[k];
  auto near = [&](int obj) {
    const auto& p = s.held == obj ? w.grid().cell_center(s.pose.cell) : s.xz[static_cast<size_t>(obj)];
    return w.distance(s.pose, p) <= kReach_m;
  };
  auto fail = [&](const std::string& why) {
    out.failure = why;
    out.trace.push_back("failed: " + why);
  };
  // Drives to a viewpoint of a point; false if there is none.
  auto drive = [&](std::array<double, 2> xz) {
    std::vector<runtime::Action> actions;
    if (w.distance(s.pose, xz) <= kReach_m && w.line_of_sight(s.pose.cell, w.grid().world_to_cell(xz[0], xz[1])))
      return true;
    // A viewpoint within 1.0 m, or, for fixtures set back behind a counter, within reach.
    if (!plan_to_view(w, s.pose, xz, 1.0, actions) && !plan_to_view(w, s.pose, xz, kReach_m, actions)) return false;
    for (auto a : actions) s.pose = w.step(s.pose, a), ++out.steps;
    return true;
  };
  auto type_of_class = [&](const std::string& cls) -> std::string {
    for (size_t k = 0; k < base.size(); ++k)
      if (base[k].type == cls) return objects[static_cast<size_t>(index[k])].type;
    return "";
  };
  const DetectorParams params;
  bool nav_ok = true;
  std::string robot_at;  // the object the robot stands at after a search
  for (int replan = 0; replan < kMaxReplans; ++replan) {
    // What the robot knows now.
    std::vector<runtime::TaskObject> known = base;
    for (size_t k = 0; k < known.size(); ++k) {
      const size_t i = static_cast<size_t>(index[k]);
      known[k].seen = s.seen[i] != 0;
      known[k].open = s.open[i] != 0;
      known[k].is_on = s.on[i] != 0;
      known[k].held = s.held == static_cast<int>(i);
      known[k].inside =
          s.seen[i] && s.inside[i] >= 0
              ? base[static_cast<size_t>(std::find(index.begin(), index.end(), s.inside[i]) - index.begin())].name
              : "";
      known[k].in = s.in[i] >= 0
                        ? base[static_cast<size_t>(std::find(index.begin(), index.end(), s.in[i]) - index.begin())].name
                        : "";
    }
    std::string why;
    const auto problem =
        runtime::household_problem(known, {parsed.action, parsed.object, parsed.subject}, &why, robot_at);
    if (!problem) {
      fail("no problem: " + why);
      break;
    }
    const auto plan = runtime::plan_task(runtime::household_domain(), *problem);
    if (!plan.found()) {
      fail(plan.reason);
      break;
    }
    bool replanning = false, stop = false;
    for (const auto& step : plan.steps) {
      out.trace.push_back(step.str());
      auto obj = [&](size_t a) -> int {
        const auto it = by_name.find(step.args[a]);
        return it == by_name.end() ? -1 : it->second;
      };
      const std::string& act = step.action;
      if (act == "search") {
        ++out.searches;
        // The object to find: the class of the planned object (its name is the class when it
        // is one the scene did not show).
        const std::string cls = [&] {
          for (const auto& t : known)
            if (t.name == step.args[1]) return t.type;
          return step.args[1];
        }();
        const std::string type = type_of_class(cls);
        bool found = false;
        if (!type.empty() && categories.count(type) && categories.at(type) >= 0) {
          DetectorSimulator detector(w, params, true);
          OrderingInputs in;
          in.world = &w;
          in.target = type;
          in.categories = &categories;
          in.seed = seed;
          in.model = &model;
          const auto agent = make_area_agent("gnn", in);
          Episode e;
          e.scene = w.scene().name;
          e.target = type;
          e.start = s.pose;
          e.seed = seed;
          const auto r = run_episode(w, e, *agent, detector, o.search_steps);
          out.steps += r.steps;
          s.pose = r.final_pose;
          if (r.success)
            for (size_t i = 0; i < n; ++i)
              if (objects[i].type == type && !w.hidden(static_cast<int>(i)) &&
                  w.distance(s.pose, s.xz[i]) <= kReach_m) {
                s.seen[i] = 1, found = true;
                robot_at = base[static_cast<size_t>(std::find(index.begin(), index.end(), static_cast<int>(i)) -
                                                    index.begin())]
                               .name;
                break;
              }
        }
        if (!found && o.open_containers && !type.empty() && categories.count(type) && categories.at(type) >= 0) {
          // Open the closed containers the model ranks likeliest for the class, and look in.
          runtime::SceneGraph graph;
          std::vector<int> scene_of;
          std::vector<int> candidates;
          for (size_t i = 0; i < n; ++i) {
            if (!objects[i].openable || s.open[i] || !is_stationary(objects[i])) continue;
            runtime::SceneObject so;
            so.label = objects[i].type;
            so.category = categories.count(objects[i].type) ? categories.at(objects[i].type) : -1;
            so.position = objects[i].position;
            so.stationary = true;
            candidates.push_back(graph.add(so));
            scene_of.push_back(static_cast<int>(i));
          }
          runtime::LinkPredictor predictor(model);
          const auto ranked = candidates.empty() ? std::vector<runtime::Ranked>{}
                                                 : predictor.rank(graph, categories.at(type), candidates);
          for (size_t r = 0; r < ranked.size() && r < static_cast<size_t>(o.containers_to_open) && !found; ++r) {
            const int c = scene_of[static_cast<size_t>(ranked[r].object)];
            if (!drive(s.xz[static_cast<size_t>(c)])) continue;
            s.open[static_cast<size_t>(c)] = 1;
            out.trace.push_back("(open " + objects[static_cast<size_t>(c)].type + ") looking for " + cls);
            for (size_t i = 0; i < n; ++i)
              if (objects[i].type == type && s.inside[i] == c) s.seen[i] = 1, found = true;
            if (found)
              robot_at = base[static_cast<size_t>(std::find(index.begin(), index.end(), c) - index.begin())].name;
          }
        }
        if (!found) {
          fail("did not find the " + cls);
          nav_ok = false;
          stop = true;
          break;
        }
        replanning = true;  // the plan goes on from the new state
        break;
      }
      if (act == "goto") {
        const int t = step.args[1] == "user" ? -2 : obj(1);
        const std::array<double, 2> xz = t == -2 ? s.user_xz : s.xz[static_cast<size_t>(t)];
        if (t == -1 || !drive(xz)) {
          fail("cannot reach the " + step.args[1]);
          nav_ok = false;
          stop = true;
          break;
        }
        continue;
      }
      // Manipulation: preconditions on the simulated state.
      const int a0 = obj(0), a1 = step.args.size() > 1 ? obj(1) : -1;
      bool ok = false;
      if (act == "pick" && a0 >= 0) {
        ok = s.held < 0 && near(a0) &&
             (s.inside[static_cast<size_t>(a0)] < 0 || s.open[static_cast<size_t>(s.inside[static_cast<size_t>(a0)])]);
        if (ok) s.held = a0, s.in[static_cast<size_t>(a0)] = -1, s.inside[static_cast<size_t>(a0)] = -1;
      } else if (act == "pick-from" && a0 >= 0 && a1 >= 0) {
        ok = s.held < 0 && near(a1) && s.open[static_cast<size_t>(a1)] && s.inside[static_cast<size_t>(a0)] == a1;
        if (ok) s.held = a0, s.inside[static_cast<size_t>(a0)] = -1;
      } else if ((act == "put" || act == "put-inside") && a0 >= 0 && a1 >= 0) {
        ok = s.held == a0 && near(a1) && objects[static_cast<size_t>(a1)].receptacle &&
             (!objects[static_cast<size_t>(a1)].openable || s.open[static_cast<size_t>(a1)]);
        if (ok) {
          s.held = -1, s.in[static_cast<size_t>(a0)] = a1,
          s.xz[static_cast<size_t>(a0)] = s.xz[static_cast<size_t>(a1)];
          if (objects[static_cast<size_t>(a1)].openable) s.inside[static_cast<size_t>(a0)] = a1;
        }
      } else if ((act == "open" || act == "close") && a0 >= 0) {
        ok = near(a0) && objects[static_cast<size_t>(a0)].openable;
        if (ok) s.open[static_cast<size_t>(a0)] = act == "open";
      } else if (act == "toggle-on" && a0 >= 0) {
        ok = near(a0) && thor_switchable(objects[static_cast<size_t>(a0)]);
        if (ok) s.on[static_cast<size_t>(a0)] = 1;
      } else if (act == "cook" && a0 >= 0 && a1 >= 0) {
        ok = s.in[static_cast<size_t>(a0)] == a1 && s.on[static_cast<size_t>(a1)] &&
             !(objects[static_cast<size_t>(a1)].openable && s.open[static_cast<size_t>(a1)]);
        if (ok) s.cooked[static_cast<size_t>(a0)] = 1;
      } else if (act == "rinse" && a0 >= 0 && a1 >= 0) {
        const int f = obj(2);
        ok = f >= 0 && s.in[static_cast<size_t>(a0)] == a1 && s.on[static_cast<size_t>(f)] && near(f);
        if (ok) s.clean[static_cast<size_t>(a0)] = 1;
      } else if (act == "slice" && a0 >= 0 && a1 >= 0) {
        ok = s.held == a1 && near(a0) && objects[static_cast<size_t>(a0)].sliceable;
        if (ok) s.sliced[static_cast<size_t>(a0)] = 1;
      } else if (act == "give" && a0 >= 0) {
        ok = s.held == a0 && w.distance(s.pose, s.user_xz) <= kReach_m;
        if (ok) s.delivered[static_cast<size_t>(a0)] = 1, s.held = -1;
      }
      if (!ok) {
        fail(step.str() + ": its preconditions do not hold in the scene");
        stop = true;
        break;
      }
    }
    if (stop || !replanning) break;
  }
  out.nav_success = nav_ok;
  // Execution: the intended goal holds in the simulated state.
  auto of_class = [&](const std::string& cls, auto&& pred) {
    for (size_t k = 0; k < base.size(); ++k)
      if (base[k].type == cls && pred(index[k])) return true;
    return false;
  };
  const std::string& x = intended.object;
  if (intended.action == "contain" && intended.subject == "hand")
    out.exe_success = of_class(x, [&](int i) { return s.delivered[static_cast<size_t>(i)] != 0; });
  else if (intended.action == "contain")
    out.exe_success = of_class(x, [&](int i) {
      const int r = s.in[static_cast<size_t>(i)];
      return r >= 0 && of_class(intended.subject, [&](int j) { return j == r; });
    });
  else if (intended.action == "cook")
    out.exe_success = of_class(x, [&](int i) {
      return s.cooked[static_cast<size_t>(i)] &&
             (intended.subject == "unknown" ||
              of_class(intended.subject, [&](int j) { return j == s.in[static_cast<size_t>(i)]; }));
    });
  else if (intended.action == "clean")
    out.exe_success = of_class(x, [&](int i) { return s.clean[static_cast<size_t>(i)] != 0; });
  else if (intended.action == "cut")
    out.exe_success = of_class(x, [&](int i) { return s.sliced[static_cast<size_t>(i)] != 0; });
  return out;
}

}  // namespace gnnav::eval
