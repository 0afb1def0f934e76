#include "gnnav/runtime/pddl_state.h"

#include <algorithm>
#include <cstddef>

#include "gnnav/common/error.h"

namespace gnnav::runtime::pddl {

Atom bind(const Atom& atom, const Binding& binding) {
  Atom out{atom.predicate, {}};
  for (const auto& x : atom.args) out.args.push_back(x[0] == '?' ? binding.at(x) : x);
  return out;
}

Formula bind(const Formula& formula, const Binding& binding) {
  Formula out;
  out.kind = formula.kind;
  if (formula.kind == Formula::Kind::kAtom) out.atom = bind(formula.atom, binding);
  for (const auto& c : formula.children) out.children.push_back(bind(c, binding));
  return out;
}

GroundAction ground_action(const Domain& domain, const std::string& name, const std::vector<std::string>& args) {
  const auto it =
      std::find_if(domain.actions.begin(), domain.actions.end(), [&](const Action& a) { return a.name == name; });
  if (it == domain.actions.end()) throw Error("domain " + domain.name + " has no action \"" + name + "\"");
  if (it->parameters.size() != args.size())
    throw Error("action \"" + name + "\" takes " + std::to_string(it->parameters.size()) + " arguments, not " +
                std::to_string(args.size()));
  Binding b;
  for (size_t i = 0; i < args.size(); ++i) b[it->parameters[i].name] = args[i];
  GroundAction g{name, args, bind(it->precondition, b), {}, {}};
  for (const auto& x : it->add) g.add.push_back(bind(x, b));
  for (const auto& x : it->del) g.del.push_back(bind(x, b));
  return g;
}

bool Facts::holds(const Formula& f) const {
  switch (f.kind) {
    case Formula::Kind::kAtom: return holds(f.atom);
    case Formula::Kind::kNot: return !holds(f.children[0]);
    case Formula::Kind::kAnd:
      return std::all_of(f.children.begin(), f.children.end(), [&](const Formula& c) { return holds(c); });
    case Formula::Kind::kOr:
      return std::any_of(f.children.begin(), f.children.end(), [&](const Formula& c) { return holds(c); });
  }
  return false;
}

void Facts::set(const Atom& ground, bool on) {
  if (on)
    atoms_.insert(ground);
  else
    atoms_.erase(ground);
}

void Facts::apply(const GroundAction& action) {
  for (const auto& a : action.del) atoms_.erase(a);
  for (const auto& a : action.add) atoms_.insert(a);
}

std::vector<std::string> Facts::find(const std::string& predicate, const std::vector<std::string>& prefix) const {
  for (auto it = atoms_.lower_bound(Atom{predicate, prefix}); it != atoms_.end() && it->predicate == predicate; ++it) {
    if (it->args.size() < prefix.size() || !std::equal(prefix.begin(), prefix.end(), it->args.begin())) break;
    if (it->args.size() > prefix.size())
      return {it->args.begin() + static_cast<std::ptrdiff_t>(prefix.size()), it->args.end()};
  }
  return {};
}

}  // namespace gnnav::runtime::pddl
