// The PDDL subset and the task planner: parsing, errors with line and column, optimal plans,
// unsolvable problems, search steps for objects the robot has not seen, and plans carried out
// on ground facts.
#include <gtest/gtest.h>

#include "gnnav/common/error.h"
#include "gnnav/runtime/household.h"
#include "gnnav/runtime/pddl.h"
#include "gnnav/runtime/pddl_state.h"
#include "gnnav/runtime/task_planner.h"

namespace gnnav::runtime {
namespace {

const char* kBlocks = R"((define (domain Move)
  (:requirements :strips :typing)
  (:types room - object)
  (:predicates (at ?r - room) (door ?a - room ?b - room) (lit ?r))
  ; walking needs an open door; lighting needs nothing
  (:action walk :parameters (?a - room ?b - room)
    :precondition (and (at ?a) (or (door ?a ?b) (door ?b ?a)))
    :effect (and (at ?b) (not (at ?a))))
  (:action light :parameters (?r - room) :precondition (and (at ?r) (not (lit ?r))) :effect (lit ?r))))";

std::string problem(const std::string& goal, const std::string& doors = "(door a b) (door b c) (door c d) (door a d)") {
  return "(define (problem p) (:domain move) (:objects a b c d e - room) (:init (at a) " + doors + ") (:goal " + goal +
         "))";
}

TEST(Pddl, ParsesTheSubset) {
  const auto d = pddl::parse_domain(kBlocks, "move.pddl");
  EXPECT_EQ(d.name, "move");  // names are case-insensitive
  ASSERT_EQ(d.actions.size(), 2u);
  EXPECT_EQ(d.actions[0].parameters.size(), 2u);
  EXPECT_EQ(d.actions[0].parameters[0].type, "room");
  EXPECT_EQ(d.actions[0].add.size(), 1u);
  EXPECT_EQ(d.actions[0].del.size(), 1u);
  EXPECT_EQ(d.arity("door"), 2);
  EXPECT_TRUE(d.is_subtype("room", "object"));
  const auto p = pddl::parse_problem(problem("(at c)"), "p.pddl", d);
  EXPECT_EQ(p.objects.size(), 5u);
  EXPECT_EQ(p.init.size(), 5u);
}

TEST(Planner, FindsAnOptimalPlan) {
  const auto d = pddl::parse_domain(kBlocks, "move.pddl");
  // a-b-c-d and a-d: c is two walks away either way; lighting it makes three actions.
  const auto plan = plan_task(d, pddl::parse_problem(problem("(and (at c) (lit c))"), "p", d));
  ASSERT_TRUE(plan.found()) << plan.reason;
  ASSERT_EQ(plan.steps.size(), 3u);
  EXPECT_EQ(plan.steps[2].str(), "(light c)");
  // The or: doors work both ways.
  const auto back = plan_task(d, pddl::parse_problem(problem("(at d)"), "p", d));
  ASSERT_TRUE(back.found());
  EXPECT_EQ(back.steps.size(), 1u);
  EXPECT_EQ(back.steps[0].str(), "(walk a d)");
}

TEST(Planner, SaysWhenThereIsNoPlan) {
  const auto d = pddl::parse_domain(kBlocks, "move.pddl");
  const auto plan = plan_task(d, pddl::parse_problem(problem("(at e)"), "p", d));  // no door to e
  EXPECT_EQ(plan.status, TaskPlan::Status::kUnsolvable);
  EXPECT_TRUE(plan.steps.empty());
  EXPECT_NE(plan.reason.find("no plan"), std::string::npos);
  TaskPlannerOptions tight;
  tight.max_states = 2;
  EXPECT_EQ(plan_task(d, pddl::parse_problem(problem("(and (at c) (lit c) (lit d))"), "p", d), tight).status,
            TaskPlan::Status::kLimit);
}

void expect_error_at(const std::string& text, const std::string& where, const std::string& what) {
  try {
    pddl::parse_domain(text, "bad.pddl");
    FAIL() << "parsed: " << text;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.pddl:" + where + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(Pddl, BrokenDomainsNameLineAndColumn) {
  expect_error_at(
      "(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x) :precondition (q ?x) :effect (p ?x)))",
      "3:46", "undeclared predicate \"q\"");
  expect_error_at("(define (domain d)\n  (:predicates (p ?x)", "2:3", "never closed");
  expect_error_at("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :effect (p ?y)))", "1:80",
                  "unknown variable \"?y\"");
  expect_error_at("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :effect (p ?x ?x)))", "1:77",
                  "takes 1 arguments");
  expect_error_at(
      "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition (forall (?x) (p)) :effect (p)))",
      "1:79", "outside the supported subset");
  expect_error_at("(define (domain d) (:predicates (p)) (:action a :parameters () :effect (or (p))))", "1:73",
                  "cannot be a disjunction");
  expect_error_at("(define (domain d))\n)", "2:1", "expected the end of the file");
  expect_error_at("(define (domain d) (:functions (f)))", "1:21", "unsupported section :functions");
}

TaskObject obj(const std::string& name, bool item, bool receptacle = false) {
  TaskObject o;
  o.name = o.type = name;
  o.item = item;
  o.receptacle = receptacle;
  return o;
}

TEST(Household, PlansSearchFirstForWhatTheRobotHasNotSeen) {
  // A kitchen the robot knows: a countertop, a fridge (closed), a sink with its faucet. The
  // apple it has not seen; the plate is on the countertop.
  std::vector<TaskObject> scene = {obj("countertop", false, true), obj("plate", true, true), obj("apple", true)};
  scene[1].seen = true;
  scene[2].seen = false;
  std::string why;
  const auto p = household_problem(scene, {"contain", "apple", "plate"}, &why);
  ASSERT_TRUE(p) << why;
  const auto plan = plan_task(household_domain(), *p);
  ASSERT_TRUE(plan.found()) << plan.reason;
  ASSERT_GE(plan.steps.size(), 4u);
  EXPECT_EQ(plan.steps[0].action, "search");
  EXPECT_EQ(plan.steps[0].args.back(), "apple");
  EXPECT_EQ(plan.steps[1].str(), "(pick apple)");
  EXPECT_EQ(plan.steps.back().str(), "(put apple plate)");
  // Once the apple is seen (next to the robot), the plan goes on without a search.
  scene[2].seen = true;
  const auto again = plan_task(household_domain(), *household_problem(scene, {"contain", "apple", "plate"}, &why));
  ASSERT_TRUE(again.found());
  for (const auto& s : again.steps) EXPECT_NE(s.action, "search");
}

TEST(Household, CooksCleansCutsAndDelivers) {
  std::vector<TaskObject> scene = {obj("microwave", false), obj("sinkbasin", false), obj("faucet", false),
                                   obj("egg", false),       obj("knife", false),     obj("bread", false),
                                   obj("mug", false)};
  scene[0].receptacle = scene[0].openable = scene[0].toggleable = scene[0].cooker = true;
  scene[1].receptacle = scene[1].sink = true;
  scene[2].toggleable = scene[2].faucet = true;
  for (int i : {3, 4, 5, 6}) scene[static_cast<size_t>(i)].item = true;
  scene[4].knife = true;
  scene[5].sliceable = true;
  std::string why;
  auto solve = [&](TaskGoal g) {
    const auto p = household_problem(scene, g, &why);
    EXPECT_TRUE(p) << why;
    return p ? plan_task(household_domain(), *p) : TaskPlan{};
  };
  const auto cook = solve({"cook", "egg", "microwave"});
  ASSERT_TRUE(cook.found()) << cook.reason;
  EXPECT_EQ(cook.steps.back().str(), "(cook egg microwave)");
  const auto clean = solve({"clean", "mug", "sink"});
  ASSERT_TRUE(clean.found()) << clean.reason;
  EXPECT_EQ(clean.steps.back().action, "rinse");
  const auto cut = solve({"cut", "bread", "knife"});
  ASSERT_TRUE(cut.found()) << cut.reason;
  EXPECT_EQ(cut.steps.back().str(), "(slice bread knife)");
  const auto give = solve({"contain", "mug", "hand"});
  ASSERT_TRUE(give.found()) << give.reason;
  EXPECT_EQ(give.steps.back().action, "give");
  // An appliance the kitchen lacks: no such object to plan with.
  EXPECT_FALSE(household_problem(scene, {"cook", "egg", "toaster"}, &why));
  EXPECT_NE(why.find("toaster"), std::string::npos);
  EXPECT_FALSE(household_problem(scene, {"cook", "unknown", "microwave"}, &why));
}

TEST(PddlState, CarriesOutAPlanOnTheFacts) {
  const auto d = pddl::parse_domain(kBlocks, "move.pddl");
  const auto p = pddl::parse_problem(problem("(and (at c) (lit c))"), "p", d);
  const auto plan = plan_task(d, p);
  ASSERT_TRUE(plan.found()) << plan.reason;
  pddl::Facts facts;
  for (const auto& a : p.init) facts.set(a);
  for (const auto& step : plan.steps) {
    const auto g = pddl::ground_action(d, step.action, step.args);
    ASSERT_TRUE(facts.holds(g.precondition)) << step.str();
    facts.apply(g);
  }
  EXPECT_TRUE(facts.holds(p.goal));
  EXPECT_EQ(facts.find("at"), std::vector<std::string>{"c"});
  EXPECT_EQ(facts.find("door", {"a"}), std::vector<std::string>{"b"});  // the first in order
  EXPECT_TRUE(facts.find("door", {"b", "a"}).empty());
  // Walking again from a, where the robot no longer is, does not hold.
  EXPECT_FALSE(facts.holds(pddl::ground_action(d, "walk", {"a", "b"}).precondition));
  EXPECT_THROW(pddl::ground_action(d, "fly", {"a"}), Error);
  EXPECT_THROW(pddl::ground_action(d, "walk", {"a"}), Error);
}

TEST(Household, GoalAtomsNameTheTaskPredicates) {
  EXPECT_EQ(household_goal_atom({"contain", "mug", "hand"}, "mug", "")->predicate, "delivered");
  EXPECT_EQ(household_goal_atom({"contain", "apple", "plate"}, "apple", "plate_2")->args,
            (std::vector<std::string>{"apple", "plate_2"}));
  EXPECT_EQ(household_goal_atom({"cook", "egg", "unknown"}, "egg", "")->predicate, "cooked");
  EXPECT_EQ(household_goal_atom({"cook", "egg", "microwave"}, "egg", "microwave")->predicate, "cooked-in");
  EXPECT_FALSE(household_goal_atom({"fry", "egg", "pan"}, "egg", "pan"));
}

}  // namespace
}  // namespace gnnav::runtime
