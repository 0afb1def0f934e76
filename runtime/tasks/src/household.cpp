#include "gnnav/runtime/household.h"

#include <algorithm>
#include <set>

extern const unsigned char gnnav_household_domain[];
extern const std::size_t gnnav_household_domain_size;

namespace gnnav::runtime {

std::string_view household_domain_pddl() {
  return {reinterpret_cast<const char*>(gnnav_household_domain), gnnav_household_domain_size};
}

const pddl::Domain& household_domain() {
  static const pddl::Domain d = pddl::parse_domain(household_domain_pddl(), "household.pddl");
  return d;
}

namespace {

// Item classes that are receptacles too, and those that can be sliced: the flags an unseen
// item gets (the scene cannot say, it has not seen it).
const std::set<std::string> kItemReceptacles = {"bowl", "box", "cup", "mug", "pan", "plate", "pot"};
const std::set<std::string> kSliceable = {"apple", "bread", "lettuce", "potato", "tomato"};
const std::set<std::string> kItems = {
    "apple",          "book",       "bottle",     "bowl",         "bread",      "butterknife", "candle",
    "cellphone",      "cloth",      "creditcard", "cup",          "dishsponge", "egg",         "fork",
    "kettle",         "keychain",   "knife",      "ladle",        "lettuce",    "mug",         "pan",
    "papertowelroll", "pen",        "pencil",     "peppershaker", "plate",      "pot",         "potato",
    "remotecontrol",  "saltshaker", "soapbar",    "soapbottle",   "spatula",    "spoon",       "spraybottle",
    "statue",         "tomato",     "towel",      "vase",         "watch",      "winebottle"};

}  // namespace

std::optional<pddl::Problem> household_problem(const std::vector<TaskObject>& scene, const TaskGoal& goal,
                                               std::string* why, const std::string& robot_at) {
  auto refuse = [&](const std::string& reason) -> std::optional<pddl::Problem> {
    if (why) *why = reason;
    return std::nullopt;
  };
  std::vector<TaskObject> objects = scene;
  std::set<std::string> keep;
  // One object of a class: a seen one first; an unseen item if the scene lacks the class.
  auto choose = [&](const std::string& cls) -> std::optional<std::string> {
    const TaskObject* best = nullptr;
    for (const auto& o : objects)
      if (o.type == cls && (!best || (o.seen && !best->seen))) best = &o;
    if (best) return best->name;
    if (!kItems.count(cls)) return std::nullopt;
    TaskObject o;
    o.name = cls;
    o.type = cls;
    o.item = true;
    o.receptacle = kItemReceptacles.count(cls) > 0;
    o.sliceable = kSliceable.count(cls) > 0;
    o.knife = cls == "knife";
    o.seen = false;
    objects.push_back(o);
    return o.name;
  };
  auto need = [&](const std::string& cls, const char* role) -> std::optional<std::string> {
    if (cls.empty() || cls == "unknown") return std::nullopt;
    auto n = choose(cls);
    if (n) keep.insert(*n);
    (void)role;
    return n;
  };
  auto all_of = [&](auto pred) {
    int n = 0;
    for (const auto& o : objects)
      if (pred(o)) keep.insert(o.name), ++n;
    return n;
  };
  pddl::Formula g;
  auto atom = [](std::string p, std::vector<std::string> args) {
    pddl::Formula f;
    f.kind = pddl::Formula::Kind::kAtom;
    f.atom = {std::move(p), std::move(args)};
    return f;
  };
  if (goal.object.empty() || goal.object == "unknown")
    return refuse("the goal names no object (\"" + goal.action + " unknown ...\")");
  const auto x = need(goal.object, "object");
  if (!x) return refuse("no " + goal.object + " here, and it is not something the robot can search for");
  if (goal.action == "contain" && goal.subject == "hand") {
    TaskObject user;
    user.name = "user";
    user.type = "user";
    objects.push_back(user);
    keep.insert("user");
    g = atom("delivered", {*x});
  } else if (goal.action == "contain") {
    const auto y = need(goal.subject, "subject");
    if (!y) return refuse("no " + goal.subject + " here to put the " + goal.object + " in");
    g = atom("in", {*x, *y});
  } else if (goal.action == "cook") {
    if (goal.subject.empty() || goal.subject == "unknown") {
      if (all_of([](const TaskObject& o) { return o.cooker; }) == 0)
        return refuse("no microwave, toaster or stove burner here");
      g = atom("cooked", {*x});
    } else {
      const auto a = need(goal.subject, "subject");
      if (!a) return refuse("no " + goal.subject + " here to cook with");
      g = atom("cooked-in", {*x, *a});
    }
  } else if (goal.action == "clean") {
    if (all_of([](const TaskObject& o) { return o.sink; }) == 0) return refuse("no sink here");
    if (all_of([](const TaskObject& o) { return o.faucet; }) == 0) return refuse("no faucet here");
    g = atom("clean", {*x});
  } else if (goal.action == "cut") {
    const auto k = need("knife", "tool");
    if (!k) return refuse("no knife");
    g = atom("sliced", {*x});
  } else {
    return refuse("unknown action \"" + goal.action + "\" (expected contain, cook, clean or cut)");
  }
  // The containers the kept (seen) items are inside, and what the robot holds.
  for (const auto& o : objects) {
    if (keep.count(o.name) && o.seen && !o.inside.empty()) keep.insert(o.inside);
    if (o.held) keep.insert(o.name);
  }

  pddl::Problem p;
  p.name = "task";
  p.domain = household_domain().name;
  p.goal = g;
  if (!robot_at.empty()) keep.insert(robot_at);
  const bool at_object = !robot_at.empty() && std::any_of(objects.begin(), objects.end(),
                                                          [&](const TaskObject& o) { return o.name == robot_at; });
  if (!at_object) {
    p.objects.push_back({"start", "place"});
    p.init.push_back({"seen", {"start"}});
  }
  p.init.push_back({"robot-at", {at_object ? robot_at : std::string("start")}});
  if (std::none_of(objects.begin(), objects.end(), [](const TaskObject& o) { return o.held; }))
    p.init.push_back({"hand-empty", {}});
  for (const auto& o : objects) {
    if (!keep.count(o.name)) continue;
    p.objects.push_back({o.name, o.item ? "item" : "place"});
    auto fact = [&](bool on, const char* pred) {
      if (on) p.init.push_back({pred, {o.name}});
    };
    fact(o.seen, "seen");
    fact(o.item, "graspable");
    fact(o.item && !o.held && (o.inside.empty() || !o.seen), "loose");  // an unseen item is found where it can be taken
    fact(o.held, "holding");
    fact(o.receptacle, "receptacle");
    fact(o.openable, "openable");
    fact(o.open, "open");
    fact(o.toggleable, "toggleable");
    fact(o.is_on, "is-on");
    fact(o.cooker, "cooker");
    fact(o.sink, "sink");
    fact(o.faucet, "faucet");
    fact(o.knife, "knife");
    fact(o.sliceable, "sliceable");
    fact(o.type == "user", "user");
    if (!o.inside.empty() && o.seen) p.init.push_back({"inside", {o.name, o.inside}});
    if (!o.in.empty() && keep.count(o.in)) p.init.push_back({"in", {o.name, o.in}});
  }
  return p;
}

}  // namespace gnnav::runtime
