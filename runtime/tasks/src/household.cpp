#include "gnnav/runtime/household.h"

#include <algorithm>
#include <cctype>
#include <set>

std::string_view gnnav_household_domain();  // domains/household.pddl, compiled in (gnnav_embed_file)

namespace gnnav::runtime {

std::string_view household_domain_pddl() { return gnnav_household_domain(); }

const pddl::Domain& household_domain() {
  static const pddl::Domain d = pddl::parse_domain(household_domain_pddl(), "household.pddl");
  return d;
}

const HouseholdTypes& household_types() {
  static const HouseholdTypes t{
      {"Apple",          "Book",       "Bottle",     "Bowl",         "Bread",      "ButterKnife", "Candle",
       "CellPhone",      "Cloth",      "CreditCard", "Cup",          "DishSponge", "Egg",         "Fork",
       "Kettle",         "KeyChain",   "Knife",      "Ladle",        "Lettuce",    "Mug",         "Pan",
       "PaperTowelRoll", "Pen",        "Pencil",     "PepperShaker", "Plate",      "Pot",         "Potato",
       "RemoteControl",  "SaltShaker", "SoapBar",    "SoapBottle",   "Spatula",    "Spoon",       "SprayBottle",
       "Statue",         "Tomato",     "Towel",      "Vase",         "Watch",      "WineBottle"},
      {"Bowl",   "Box",    "Cabinet",    "CoffeeMachine", "CounterTop", "Cup",    "DiningTable",
       "Drawer", "Fridge", "GarbageCan", "Microwave",     "Mug",        "Pan",    "Plate",
       "Pot",    "Shelf",  "SideTable",  "Sink",          "Sofa",       "Toaster"},
      {"Bowl", "ButterKnife", "Cup", "Fork", "Knife", "Ladle", "Mug", "Pan", "Plate", "Pot", "Spatula", "Spoon"},
      {"Apple", "Bread", "Lettuce", "Potato", "Tomato"},
      // What the paper's cook task heats (in AI2-THOR only bread, eggs and potatoes change when
      // cooked, but people warm tomatoes and the like too).
      {"Apple", "Bread", "Egg", "Lettuce", "Potato", "Tomato"}};
  return t;
}

namespace {

std::string lower_case(const std::string& type) {
  std::string s;
  for (char c : type) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return s;
}

std::set<std::string> lower_case(const std::vector<std::string>& types) {
  std::set<std::string> out;
  for (const auto& t : types) out.insert(lower_case(t));
  return out;
}

// The classes an unseen item may have (the problem's PDDL types are lower case), and the flags
// it gets: the scene cannot say, it has not seen it.
const std::set<std::string>& item_classes() {
  static const std::set<std::string> s = lower_case(household_types().pickupable);
  return s;
}
bool item_is_receptacle(const std::string& cls) {
  static const std::set<std::string> s = lower_case(household_types().receptacle);
  return s.count(cls) > 0;
}
bool item_is_sliceable(const std::string& cls) {
  static const std::set<std::string> s = lower_case(household_types().sliceable);
  return s.count(cls) > 0;
}

// The objects a problem is drawn from (the scene's, and an unseen item for each class the goal
// needs that the scene lacks) and the names of those the problem keeps.
struct HouseholdDraft {
  std::vector<TaskObject> objects;
  std::set<std::string> keep;
};

// One object of a class: a seen one first; an unseen item if the scene lacks the class.
std::optional<std::string> choose_household_object(HouseholdDraft& d, const std::string& cls) {
  const TaskObject* best = nullptr;
  for (const auto& o : d.objects)
    if (o.type == cls && (!best || (o.seen && !best->seen))) best = &o;
  if (best) return best->name;
  if (!item_classes().count(cls)) return std::nullopt;
  TaskObject o;
  o.name = cls;
  o.type = cls;
  o.item = true;
  o.receptacle = item_is_receptacle(cls);
  o.sliceable = item_is_sliceable(cls);
  o.knife = cls == "knife";
  o.seen = false;
  d.objects.push_back(o);
  return o.name;
}

// The object the goal needs of a class, kept; nullopt for no class ("unknown") or none to have.
std::optional<std::string> need_household_object(HouseholdDraft& d, const std::string& cls) {
  if (cls.empty() || cls == "unknown") return std::nullopt;
  auto n = choose_household_object(d, cls);
  if (n) d.keep.insert(*n);
  return n;
}

// Keeps every object with the property (the task may use any sink, any cooker); how many.
int keep_every_household_object(HouseholdDraft& d, bool TaskObject::*property) {
  int n = 0;
  for (const auto& o : d.objects)
    if (o.*property) d.keep.insert(o.name), ++n;
  return n;
}

// The goal's atom over the objects chosen for it (kept in the draft), or the reason in `why`.
std::optional<pddl::Atom> household_goal(HouseholdDraft& d, const TaskGoal& goal, std::string& why) {
  auto refuse = [&](const std::string& reason) -> std::optional<pddl::Atom> {
    why = reason;
    return std::nullopt;
  };
  if (goal.object.empty() || goal.object == "unknown")
    return refuse("the goal names no object (\"" + goal.action + " unknown ...\")");
  const auto x = need_household_object(d, goal.object);
  if (!x) return refuse("no " + goal.object + " here, and it is not something the robot can search for");
  std::optional<std::string> y;
  if (goal.action == "contain" && goal.subject == "hand") {
    TaskObject user;
    user.name = "user";
    user.type = "user";
    d.objects.push_back(user);
    d.keep.insert("user");
  } else if (goal.action == "contain") {
    y = need_household_object(d, goal.subject);
    if (!y) return refuse("no " + goal.subject + " here to put the " + goal.object + " in");
  } else if (goal.action == "cook") {
    if (goal.subject.empty() || goal.subject == "unknown") {
      if (keep_every_household_object(d, &TaskObject::cooker) == 0)
        return refuse("no microwave, toaster or stove burner here");
    } else if (!(y = need_household_object(d, goal.subject))) {
      return refuse("no " + goal.subject + " here to cook with");
    }
  } else if (goal.action == "clean") {
    if (keep_every_household_object(d, &TaskObject::sink) == 0) return refuse("no sink here");
    if (keep_every_household_object(d, &TaskObject::faucet) == 0) return refuse("no faucet here");
  } else if (goal.action == "cut") {
    if (!need_household_object(d, "knife")) return refuse("no knife");
  }
  const auto atom = household_goal_atom(goal, *x, y.value_or(""));
  if (!atom) return refuse("unknown action \"" + goal.action + "\" (expected contain, cook, clean or cut)");
  return atom;
}

// The containers the kept (seen) items are inside, and what the robot holds.
void keep_household_containers_and_held(HouseholdDraft& d) {
  for (const auto& o : d.objects) {
    if (d.keep.count(o.name) && o.seen && !o.inside.empty()) d.keep.insert(o.inside);
    if (o.held) d.keep.insert(o.name);
  }
}

// Where the robot starts: at the object it stands at, or at a start place of its own; its hand.
void add_household_robot(pddl::Problem& p, HouseholdDraft& d, const std::string& robot_at) {
  if (!robot_at.empty()) d.keep.insert(robot_at);
  const bool at_object = !robot_at.empty() && std::any_of(d.objects.begin(), d.objects.end(),
                                                          [&](const TaskObject& o) { return o.name == robot_at; });
  if (!at_object) {
    p.objects.push_back({"start", "place"});
    p.init.push_back({"seen", {"start"}});
  }
  p.init.push_back({"robot-at", {at_object ? robot_at : std::string("start")}});
  if (std::none_of(d.objects.begin(), d.objects.end(), [](const TaskObject& o) { return o.held; }))
    p.init.push_back({"hand-empty", {}});
}

// A kept object and what the robot knows of it.
void add_household_object(pddl::Problem& p, const TaskObject& o, const std::set<std::string>& keep) {
  p.objects.push_back({o.name, o.item ? "item" : "place"});
  auto fact = [&](bool on, const char* pred) {
    if (on) p.init.push_back({pred, {o.name}});
  };
  fact(o.seen, "seen");
  fact(o.item, "graspable");
  fact(o.item && !o.held && (o.inside.empty() || !o.seen), "loose");  // an unseen item is found where it can be taken
  fact(o.held, "holding");
  for (const char* trait : household_traits(o)) p.init.push_back({trait, {o.name}});
  fact(o.type == "user", "user");
  if (!o.inside.empty() && o.seen) p.init.push_back({"inside", {o.name, o.inside}});
  if (!o.in.empty() && keep.count(o.in)) p.init.push_back({"in", {o.name, o.in}});
}

}  // namespace

std::vector<const char*> household_traits(const TaskObject& o) {
  const std::pair<bool, const char*> traits[] = {
      {o.receptacle, "receptacle"}, {o.openable, "openable"},  {o.open, "open"}, {o.toggleable, "toggleable"},
      {o.is_on, "is-on"},           {o.cooker, "cooker"},      {o.sink, "sink"}, {o.faucet, "faucet"},
      {o.knife, "knife"},           {o.sliceable, "sliceable"}};
  std::vector<const char*> out;
  for (const auto& [on, name] : traits)
    if (on) out.push_back(name);
  return out;
}

std::optional<pddl::Atom> household_goal_atom(const TaskGoal& goal, const std::string& x, const std::string& y) {
  if (goal.action == "contain" && goal.subject == "hand") return pddl::Atom{"delivered", {x}};
  if (goal.action == "contain") return pddl::Atom{"in", {x, y}};
  if (goal.action == "cook" && (goal.subject.empty() || goal.subject == "unknown")) return pddl::Atom{"cooked", {x}};
  if (goal.action == "cook") return pddl::Atom{"cooked-in", {x, y}};
  if (goal.action == "clean") return pddl::Atom{"clean", {x}};
  if (goal.action == "cut") return pddl::Atom{"sliced", {x}};
  return std::nullopt;
}

std::optional<pddl::Problem> household_problem(const std::vector<TaskObject>& scene, const TaskGoal& goal,
                                               std::string* why, const std::string& robot_at) {
  HouseholdDraft d{scene, {}};
  std::string reason;
  const auto g = household_goal(d, goal, reason);
  if (!g) {
    if (why) *why = reason;
    return std::nullopt;
  }
  keep_household_containers_and_held(d);
  pddl::Problem p;
  p.name = "task";
  p.domain = household_domain().name;
  p.goal.kind = pddl::Formula::Kind::kAtom;
  p.goal.atom = *g;
  add_household_robot(p, d, robot_at);
  for (const auto& o : d.objects)
    if (d.keep.count(o.name)) add_household_object(p, o, d.keep);
  return p;
}

}  // namespace gnnav::runtime
