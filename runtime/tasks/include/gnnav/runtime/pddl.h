#pragma once
// The PDDL subset household domains use (STRIPS with negative and disjunctive preconditions,
// optional typing):
//   (define (domain NAME) [(:requirements ...)] [(:types t1 t2 - parent ...)]
//     (:predicates (p ?x [- type] ...) ...)
//     (:action NAME :parameters (?x [- type] ...) :precondition F :effect E) ...)
//   (define (problem NAME) (:domain NAME) (:objects a b [- type] ...) (:init atom ...) (:goal F))
// F is an atom, (and F ...), (or F ...) or (not F); E is an atom, (not atom) or (and E ...).
// Names are case-insensitive (kept lower-case); ; starts a comment. Every error names the
// source, the line and the column, and what was expected.
#include <compare>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::runtime::pddl {

struct Atom {
  std::string predicate;
  std::vector<std::string> args;  // "?x" for a variable, else an object name
  bool operator==(const Atom&) const = default;
  auto operator<=>(const Atom&) const = default;  // by predicate, then arguments: sets of facts
};

struct Formula {
  enum class Kind { kAtom, kNot, kAnd, kOr };
  Kind kind = Kind::kAnd;  // an empty (and) is true
  Atom atom;               // kAtom
  std::vector<Formula> children;
};

struct TypedName {
  std::string name, type;  // type "object" when untyped
};

struct Action {
  std::string name;
  std::vector<TypedName> parameters;
  Formula precondition;
  std::vector<Atom> add, del;  // the effect's positive and negative literals
};

struct Domain {
  std::string name;
  std::vector<TypedName> types;                         // each type and its parent ("object" at the root)
  std::vector<std::pair<std::string, int>> predicates;  // name, arity
  std::vector<Action> actions;
  bool is_subtype(const std::string& type, const std::string& of) const;
  int arity(const std::string& predicate) const;  // -1 if undeclared
};

struct Problem {
  std::string name, domain;
  std::vector<TypedName> objects;
  std::vector<Atom> init;
  Formula goal;
};

// Throw gnnav::Error("SOURCE:LINE:COL: ...") on malformed input, undeclared predicates or
// types, wrong arities, unknown variables or objects.
Domain parse_domain(std::string_view text, const std::string& source);
Problem parse_problem(std::string_view text, const std::string& source, const Domain& domain);

}  // namespace gnnav::runtime::pddl
