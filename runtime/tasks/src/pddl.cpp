#include "gnnav/runtime/pddl.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "gnnav/common/error.h"

namespace gnnav::runtime::pddl {
namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kMaxSize = 4 << 20;

// An s-expression: a symbol or a list, with where it starts.
struct Node {
  bool list = false;
  std::string symbol;  // lower-cased
  std::vector<Node> items;
  int line = 1, col = 1;
};

class Reader {
 public:
  Reader(std::string_view text, const std::string& source) : text_(text), source_(source) {
    if (text.size() > kMaxSize) throw Error(source + ": larger than " + std::to_string(kMaxSize) + " bytes");
  }
  Node read_document() {
    skip();
    if (pos_ >= text_.size()) fail(line_, col_, "expected \"(define ...\"");
    Node n = read(0);
    skip();
    if (pos_ < text_.size()) fail(line_, col_, "expected the end of the file after the definition");
    return n;
  }
  [[noreturn]] void fail(int line, int col, const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
  }

 private:
  void advance() {
    if (text_[pos_] == '\n')
      ++line_, col_ = 1;
    else
      ++col_;
    ++pos_;
  }
  void skip() {
    while (pos_ < text_.size()) {
      if (std::isspace(static_cast<unsigned char>(text_[pos_])))
        advance();
      else if (text_[pos_] == ';')
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      else
        break;
    }
  }
  Node read(int depth) {
    if (depth > kMaxDepth) fail(line_, col_, "nesting deeper than " + std::to_string(kMaxDepth));
    Node n;
    n.line = line_, n.col = col_;
    if (text_[pos_] == ')') fail(line_, col_, "unexpected \")\"");
    if (text_[pos_] == '(') {
      n.list = true;
      advance();
      while (true) {
        skip();
        if (pos_ >= text_.size()) fail(n.line, n.col, "this \"(\" is never closed");
        if (text_[pos_] == ')') {
          advance();
          return n;
        }
        n.items.push_back(read(depth + 1));
      }
    }
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) && text_[pos_] != '(' &&
           text_[pos_] != ')' && text_[pos_] != ';') {
      const unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (c < 0x21 || c > 0x7e) fail(line_, col_, "unexpected byte in a name");
      n.symbol.push_back(static_cast<char>(std::tolower(c)));
      advance();
    }
    return n;
  }
  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1, col_ = 1;
};

struct Context {
  const Reader& reader;
  [[noreturn]] void fail(const Node& n, const std::string& what) const { reader.fail(n.line, n.col, what); }
  const std::string& symbol(const Node& n, const char* what) const {
    if (n.list || n.symbol.empty()) fail(n, std::string("expected ") + what);
    return n.symbol;
  }
  const Node& list(const Node& n, const char* what) const {
    if (!n.list) fail(n, std::string("expected ") + what);
    return n;
  }
};

// "a b - t c - u d" -> (a t) (b t) (c u) (d object)
std::vector<TypedName> typed_list(const Context& cx, const std::vector<Node>& items, size_t from, bool variables) {
  std::vector<TypedName> out;
  size_t pending = 0;
  for (size_t i = from; i < items.size(); ++i) {
    const std::string& s = cx.symbol(items[i], variables ? "a ?variable" : "a name");
    if (s == "-") {
      if (i + 1 >= items.size() || pending == 0) cx.fail(items[i], "expected names before \"-\" and a type after it");
      const std::string& type = cx.symbol(items[++i], "a type");
      for (size_t k = out.size() - pending; k < out.size(); ++k) out[k].type = type;
      pending = 0;
      continue;
    }
    if (variables != (s[0] == '?'))
      cx.fail(items[i], variables ? "expected a ?variable" : "expected a name, not a ?variable");
    out.push_back({s, "object"});
    ++pending;
  }
  return out;
}

Atom atom_of(const Context& cx, const Node& n, const Domain& d, const std::set<std::string>& variables,
             const std::set<std::string>* objects) {
  cx.list(n, "an atom \"(predicate ...)\"");
  if (n.items.empty()) cx.fail(n, "expected a predicate name in \"()\"");
  Atom a;
  a.predicate = cx.symbol(n.items[0], "a predicate name");
  const int arity = d.arity(a.predicate);
  if (arity < 0) cx.fail(n.items[0], "undeclared predicate \"" + a.predicate + "\"");
  if (static_cast<int>(n.items.size()) - 1 != arity)
    cx.fail(n, "predicate \"" + a.predicate + "\" takes " + std::to_string(arity) + " arguments, not " +
                   std::to_string(n.items.size() - 1));
  for (size_t i = 1; i < n.items.size(); ++i) {
    const std::string& s = cx.symbol(n.items[i], "an argument");
    if (s[0] == '?' ? !variables.count(s) : (objects && !objects->count(s)))
      cx.fail(n.items[i], (s[0] == '?' ? "unknown variable \"" : "unknown object \"") + s + "\"");
    a.args.push_back(s);
  }
  return a;
}

Formula formula_of(const Context& cx, const Node& n, const Domain& d, const std::set<std::string>& vars,
                   const std::set<std::string>* objects) {
  cx.list(n, "a formula");
  Formula f;
  if (n.items.empty()) return f;  // () as an empty conjunction
  const std::string& head = cx.symbol(n.items[0], "\"and\", \"or\", \"not\" or a predicate");
  if (head == "and" || head == "or") {
    f.kind = head == "and" ? Formula::Kind::kAnd : Formula::Kind::kOr;
    for (size_t i = 1; i < n.items.size(); ++i) f.children.push_back(formula_of(cx, n.items[i], d, vars, objects));
  } else if (head == "not") {
    if (n.items.size() != 2) cx.fail(n, "expected exactly one formula in \"(not ...)\"");
    f.kind = Formula::Kind::kNot;
    f.children.push_back(formula_of(cx, n.items[1], d, vars, objects));
  } else if (head == "forall" || head == "exists" || head == "imply" || head == "when") {
    cx.fail(n.items[0], "\"" + head + "\" is outside the supported subset (and, or, not)");
  } else {
    f.kind = Formula::Kind::kAtom;
    f.atom = atom_of(cx, n, d, vars, objects);
  }
  return f;
}

void effect_of(const Context& cx, const Node& n, const Domain& d, const std::set<std::string>& vars, Action& a) {
  cx.list(n, "an effect");
  if (n.items.empty()) return;
  const std::string& head = cx.symbol(n.items[0], "\"and\", \"not\" or a predicate");
  if (head == "and") {
    for (size_t i = 1; i < n.items.size(); ++i) effect_of(cx, n.items[i], d, vars, a);
  } else if (head == "not") {
    if (n.items.size() != 2) cx.fail(n, "expected exactly one atom in \"(not ...)\"");
    a.del.push_back(atom_of(cx, n.items[1], d, vars, nullptr));
  } else if (head == "or") {
    cx.fail(n.items[0], "an effect cannot be a disjunction");
  } else {
    a.add.push_back(atom_of(cx, n, d, vars, nullptr));
  }
}

const Node& define_of(const Context& cx, const Node& doc, const char* kind, std::string& name) {
  cx.list(doc, "\"(define ...)\"");
  if (doc.items.size() < 2 || cx.symbol(doc.items[0], "\"define\"") != "define")
    cx.fail(doc, "expected \"(define ...)\"");
  const Node& head = cx.list(doc.items[1], (std::string("\"(") + kind + " NAME)\"").c_str());
  if (head.items.size() != 2 || cx.symbol(head.items[0], kind) != kind)
    cx.fail(head, std::string("expected \"(") + kind + " NAME)\"");
  name = cx.symbol(head.items[1], "a name");
  return doc;
}

// A whole "(define (KIND NAME) (:section ...) ...)" document, read, with its context for errors;
// section(i) is the i-th section after the head, with its name.
struct Definition {
  Reader reader;
  Node doc;
  Context cx;
  Definition(std::string_view text, const std::string& source, const char* kind, std::string& name)
      : reader(text, source), doc(reader.read_document()), cx{reader} {
    define_of(cx, doc, kind, name);
  }
  Definition(const Definition&) = delete;
  Definition& operator=(const Definition&) = delete;
  size_t sections() const { return doc.items.size() < 2 ? 0 : doc.items.size() - 2; }
  std::pair<const Node&, const std::string&> section(size_t i) const {
    const Node& s = cx.list(doc.items[i + 2], "a section \"(:...)\"");
    if (s.items.empty()) cx.fail(s, "expected a section name");
    return {s, cx.symbol(s.items[0], "a section name")};
  }
};

void declare_predicates(const Context& cx, const Node& s, Domain& d) {
  for (size_t k = 1; k < s.items.size(); ++k) {
    const Node& p = cx.list(s.items[k], "a predicate \"(name ?x ...)\"");
    if (p.items.empty()) cx.fail(p, "expected a predicate name");
    const std::string& name = cx.symbol(p.items[0], "a predicate name");
    if (d.arity(name) >= 0) cx.fail(p.items[0], "predicate \"" + name + "\" declared twice");
    d.predicates.emplace_back(name, static_cast<int>(typed_list(cx, p.items, 1, true).size()));
  }
}

bool is_declared_type(const Domain& d, const std::string& type) {
  return type == "object" ||
         std::any_of(d.types.begin(), d.types.end(), [&](const TypedName& t) { return t.name == type; });
}

// "(:action NAME :parameters (...) :precondition F :effect E)"
Action action_of(const Context& cx, const Node& s, const Domain& d) {
  Action a;
  if (s.items.size() < 2) cx.fail(s, "expected an action name");
  a.name = cx.symbol(s.items[1], "an action name");
  std::set<std::string> vars;
  bool has_effect = false;
  for (size_t k = 2; k < s.items.size(); k += 2) {
    const std::string& part = cx.symbol(s.items[k], ":parameters, :precondition or :effect");
    if (k + 1 >= s.items.size()) cx.fail(s.items[k], "expected a value after " + part);
    const Node& v = s.items[k + 1];
    if (part == ":parameters") {
      a.parameters = typed_list(cx, cx.list(v, "a parameter list").items, 0, true);
      for (const auto& p : a.parameters) {
        if (!vars.insert(p.name).second) cx.fail(v, "parameter " + p.name + " twice");
        if (!is_declared_type(d, p.type)) cx.fail(v, "undeclared type \"" + p.type + "\"");
      }
    } else if (part == ":precondition") {
      a.precondition = formula_of(cx, v, d, vars, nullptr);
    } else if (part == ":effect") {
      effect_of(cx, v, d, vars, a);
      has_effect = true;
    } else {
      cx.fail(s.items[k], "expected :parameters, :precondition or :effect, not " + part);
    }
  }
  if (!has_effect) cx.fail(s, "action \"" + a.name + "\" has no :effect");
  return a;
}

}  // namespace

bool Domain::is_subtype(const std::string& type, const std::string& of) const {
  std::string t = type;
  for (int guard = 0; guard < 1000; ++guard) {
    if (t == of || of == "object") return true;
    const auto it = std::find_if(types.begin(), types.end(), [&](const TypedName& x) { return x.name == t; });
    if (it == types.end() || it->type == t) return false;
    t = it->type;
  }
  return false;
}

int Domain::arity(const std::string& p) const {
  for (const auto& [n, a] : predicates)
    if (n == p) return a;
  return -1;
}

Domain parse_domain(std::string_view text, const std::string& source) {
  Domain d;
  const Definition def(text, source, "domain", d.name);
  const Context& cx = def.cx;
  std::set<std::string> seen_sections;
  for (size_t i = 0; i < def.sections(); ++i) {
    const auto [s, key] = def.section(i);
    if (key != ":action" && !seen_sections.insert(key).second) cx.fail(s.items[0], "a second " + key + " section");
    if (key == ":requirements") continue;
    if (key == ":types") {
      d.types = typed_list(cx, s.items, 1, false);
    } else if (key == ":predicates") {
      declare_predicates(cx, s, d);
    } else if (key == ":action") {
      Action a = action_of(cx, s, d);
      if (std::any_of(d.actions.begin(), d.actions.end(), [&](const Action& x) { return x.name == a.name; }))
        cx.fail(s.items[1], "action \"" + a.name + "\" defined twice");
      d.actions.push_back(std::move(a));
    } else {
      cx.fail(s.items[0], "unsupported section " + key + " (expected :requirements, :types, :predicates or :action)");
    }
  }
  return d;
}

Problem parse_problem(std::string_view text, const std::string& source, const Domain& d) {
  Problem p;
  const Definition def(text, source, "problem", p.name);
  const Context& cx = def.cx;
  std::set<std::string> objects;
  bool has_goal = false;
  for (size_t i = 0; i < def.sections(); ++i) {
    const auto [s, key] = def.section(i);
    if (key == ":domain") {
      if (s.items.size() != 2) cx.fail(s, "expected \"(:domain NAME)\"");
      p.domain = cx.symbol(s.items[1], "a domain name");
      if (p.domain != d.name)
        cx.fail(s.items[1], "the problem is for domain \"" + p.domain + "\", not \"" + d.name + "\"");
    } else if (key == ":objects") {
      p.objects = typed_list(cx, s.items, 1, false);
      for (const auto& o : p.objects) {
        if (!objects.insert(o.name).second) cx.fail(s, "object \"" + o.name + "\" declared twice");
        if (!is_declared_type(d, o.type)) cx.fail(s, "undeclared type \"" + o.type + "\" of object \"" + o.name + "\"");
      }
    } else if (key == ":init") {
      for (size_t k = 1; k < s.items.size(); ++k) p.init.push_back(atom_of(cx, s.items[k], d, {}, &objects));
    } else if (key == ":goal") {
      if (s.items.size() != 2) cx.fail(s, "expected \"(:goal FORMULA)\"");
      p.goal = formula_of(cx, s.items[1], d, {}, &objects);
      has_goal = true;
    } else if (key != ":requirements") {
      cx.fail(s.items[0], "unsupported section " + key + " (expected :domain, :objects, :init or :goal)");
    }
  }
  if (!has_goal) cx.fail(def.doc, "the problem has no :goal");
  return p;
}

}  // namespace gnnav::runtime::pddl
