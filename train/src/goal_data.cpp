#include "gnnav/train/goal_data.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/random.h"
#include "gnnav/common/text_lines.h"
#include "gnnav/models/goal_model.h"
#include "gnnav/runtime/household.h"

std::string_view gnnav_cut_templates();
std::string_view gnnav_goal_phrasings();
std::string_view gnnav_goal_lexicon();
std::string_view gnnav_goal_defaults();

namespace gnnav::train {

std::string_view builtin_cut_templates() { return gnnav_cut_templates(); }
std::string_view builtin_goal_phrasings() { return gnnav_goal_phrasings(); }
std::string_view builtin_goal_lexicon() { return gnnav_goal_lexicon(); }
std::string_view builtin_goal_defaults() { return gnnav_goal_defaults(); }

namespace {

constexpr int kClean = 0, kCook = 1, kCut = 2, kPlace = 3, kDeliver = 4;

// AI2-THOR object types by kind, when no object_types.csv is given: the household domain's list.
const runtime::HouseholdTypes& kTypes = runtime::household_types();
const std::vector<std::string> kStructure = {"Floor", "Wall", "Ceiling"};

std::string label_of(const std::string& type) {
  std::string s;
  for (char c : type) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return s;
}
std::string text_of(const std::string& type) {
  std::string s;
  for (size_t i = 0; i < type.size(); ++i) {
    const char c = type[i];
    if (i > 0 && std::isupper(static_cast<unsigned char>(c)) && !std::isupper(static_cast<unsigned char>(type[i - 1])))
      s.push_back(' ');
    s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return s;
}

// The types by kind, as labels; `compatible`: pickupable label -> receptacle labels it goes in or on.
struct Kinds {
  std::vector<std::string> all, pickupable, receptacle, cleanable, sliceable, cookable;
  std::map<std::string, std::vector<std::string>> compatible;
};

std::vector<std::string> labels(const std::vector<std::string>& types) {
  std::vector<std::string> out;
  for (const auto& t : types) out.push_back(label_of(t));
  return out;
}

Kinds builtin_kinds() {
  Kinds k;
  std::set<std::string> all;
  for (const auto* list : {&kTypes.pickupable, &kTypes.receptacle, &kTypes.cleanable, &kTypes.sliceable})
    for (const auto& t : *list) all.insert(t);
  k.all.assign(all.begin(), all.end());
  k.pickupable = labels(kTypes.pickupable);
  k.receptacle = labels(kTypes.receptacle);
  k.cleanable = labels(kTypes.cleanable);
  k.sliceable = labels(kTypes.sliceable);
  k.cookable = labels(kTypes.cookable);
  return k;
}

// One CSV line's fields ("a,\"b, c\",d"); quotes double inside quoted fields.
std::vector<std::string> csv_fields(std::string_view line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      out.back().push_back('"'), ++i;
    else if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

std::vector<std::string> split_semicolons(const std::string& s) {
  std::vector<std::string> out;
  size_t b = 0;
  for (size_t e; b <= s.size(); b = e + 1) {
    e = s.find(';', b);
    if (e == std::string::npos) e = s.size();
    if (e > b) out.push_back(s.substr(b, e - b));
  }
  return out;
}

Kinds read_kinds(const std::filesystem::path& csv) {
  Kinds k;
  std::map<std::string, size_t> col;
  std::set<std::string> utensils(kTypes.cleanable.begin(), kTypes.cleanable.end());
  for_each_line(read_whole_file(csv), [&](std::string_view line, size_t no) {
    if (line.empty()) return;
    const auto f = csv_fields(line);
    if (col.empty()) {
      for (size_t i = 0; i < f.size(); ++i) col[f[i]] = i;
      for (const char* need : {"objectType", "receptacle", "pickupable", "sliceable", "actionableProperties",
                               "defaultCompatibleReceptacles"})
        if (!col.count(need)) throw Error(csv.string() + ": line 1: expected a column \"" + need + "\"");
      return;
    }
    if (f.size() < col.size())
      throw Error(csv.string() + ": line " + std::to_string(no) + ": expected " + std::to_string(col.size()) +
                  " fields");
    auto at = [&](const char* c) { return f[col[c]]; };
    const std::string type = at("objectType");
    if (std::find(kStructure.begin(), kStructure.end(), type) != kStructure.end()) return;
    // A slice or a cracked egg is a state of its whole object, which goals name ("tomato slices" is tomato).
    if (type.size() > 6 &&
        (type.compare(type.size() - 6, 6, "Sliced") == 0 || type.compare(type.size() - 7, 7, "Cracked") == 0))
      return;
    const std::string label = label_of(type);
    k.all.push_back(type);
    if (at("pickupable") == "True") k.pickupable.push_back(label);
    if (at("receptacle") == "True") k.receptacle.push_back(label);
    if (at("sliceable") == "True" && type != "Egg") k.sliceable.push_back(label);
    if (at("actionableProperties").find("Dirtyable") != std::string::npos || utensils.count(type))
      k.cleanable.push_back(label);
    for (const auto& r : split_semicolons(at("defaultCompatibleReceptacles")))
      k.compatible[label].push_back(label_of(r));
  });
  if (k.all.empty()) throw Error(csv.string() + ": no object types");
  for (const auto& l : labels(kTypes.cookable))
    if (std::find(k.pickupable.begin(), k.pickupable.end(), l) != k.pickupable.end()) k.cookable.push_back(l);
  // Beds and mirrors get dirty in AI2-THOR, but nobody washes them in a sink.
  k.cleanable.erase(std::remove_if(k.cleanable.begin(), k.cleanable.end(),
                                   [](const std::string& l) { return l == "bed" || l == "mirror"; }),
                    k.cleanable.end());
  return k;
}

models::GoalVocabulary make_vocabulary(const Kinds& kinds, const GoalSources& src) {
  models::GoalVocabulary v;
  for (const auto& t : kinds.all) v.types[label_of(t)] = text_of(t);
  v.types.emplace("hand", "hand");
  const bool own_lex = !src.lexicon.empty(), own_def = !src.defaults.empty();
  v.lexicon = parse_goal_lexicon(own_lex ? read_whole_file(src.lexicon) : std::string(builtin_goal_lexicon()),
                                 own_lex ? src.lexicon.string() : "goal_lexicon.tsv (built in)");
  v.defaults = parse_goal_defaults(own_def ? read_whole_file(src.defaults) : std::string(builtin_goal_defaults()),
                                   own_def ? src.defaults.string() : "goal_subject_defaults.tsv (built in)");
  for (auto it = v.lexicon.begin(); it != v.lexicon.end();)  // a word for a type this vocabulary lacks
    it = v.types.count(it->second) ? std::next(it) : v.lexicon.erase(it);
  v.subjects["cook"] = {"microwave", "pan", "pot", "stoveburner", "toaster"};
  v.subjects["cut"] = {"butterknife", "knife"};
  v.subjects["contain"] = kinds.receptacle;
  v.index();
  return v;
}

// Token indices whose word names `label` (type_at), for the pointer targets.
std::vector<int> words_naming(const models::GoalVocabulary& v, const std::vector<std::string>& tokens,
                              const std::string& label) {
  std::vector<int> out;
  if (label.empty() || label == "unknown") return out;
  for (size_t i = 0; i < tokens.size(); ++i)
    if (v.type_at(tokens, i) == label) out.push_back(static_cast<int>(i));
  return out;
}

// An example from its text, task and intended object and subject labels ("" or "unknown":
// none named): the pointer targets are the words naming them, and the goal is what
// decode_goal makes of those, so labels and decoding agree by construction.
GoalExample make_example(const models::GoalVocabulary& v, std::string text, int task, const std::string& object,
                         const std::string& subject, std::string group) {
  GoalExample e;
  const auto tokens = models::tokenize(text);
  e.text = std::move(text);
  e.task = task;
  e.object_words = words_naming(v, tokens, object);
  if (task == kCook || task == kCut || task == kPlace) e.subject_words = words_naming(v, tokens, subject);
  auto named = [&](size_t i) { return v.type_at(tokens, i); };
  e.goal = models::decode_goal(v, task, e.object_words.empty() ? -1 : e.object_words.front(),
                               e.subject_words.empty() ? -1 : e.subject_words.front(), tokens.size(), named);
  e.group = std::move(group);
  return e;
}

}  // namespace

std::map<std::string, std::string> parse_goal_lexicon(std::string_view text, const std::string& name) {
  std::map<std::string, std::string> out;
  for_each_line(text, [&](std::string_view line, size_t no) {
    if (line.empty() || line.front() == '#') return;
    const size_t t = line.find('\t');
    if (t == std::string_view::npos || t == 0 || t + 1 >= line.size() ||
        line.find('\t', t + 1) != std::string_view::npos)
      throw Error(name + ": line " + std::to_string(no) + ": expected word<TAB>type");
    out[std::string(line.substr(0, t))] = std::string(line.substr(t + 1));
  });
  return out;
}

std::vector<models::GoalDefault> parse_goal_defaults(std::string_view text, const std::string& name) {
  std::vector<models::GoalDefault> out;
  for_each_line(text, [&](std::string_view line, size_t no) {
    if (line.empty() || line.front() == '#') return;
    const size_t t1 = line.find('\t'), t2 = t1 == std::string_view::npos ? t1 : line.find('\t', t1 + 1);
    if (t2 == std::string_view::npos || line.find('\t', t2 + 1) != std::string_view::npos || t1 == 0 || t2 == t1 + 1 ||
        t2 + 1 >= line.size())
      throw Error(name + ": line " + std::to_string(no) + ": expected action<TAB>object<TAB>subject");
    out.push_back({std::string(line.substr(0, t1)), std::string(line.substr(t1 + 1, t2 - t1 - 1)),
                   std::string(line.substr(t2 + 1))});
  });
  return out;
}

// ---- the SGL and cut templates ----
namespace {

std::string replace_word(std::string s, const std::string& slot, const std::string& with) {
  // Replaces the slot as a whole word ("obj1" but not inside "obj12").
  for (size_t at = s.find(slot); at != std::string::npos; at = s.find(slot, at + with.size())) {
    const bool left = at == 0 || !std::isalnum(static_cast<unsigned char>(s[at - 1]));
    const bool right = at + slot.size() >= s.size() || !std::isalnum(static_cast<unsigned char>(s[at + slot.size()]));
    if (left && right)
      s.replace(at, slot.size(), with);
    else
      at += 1;
  }
  return s;
}

struct Group {
  std::string task, key;  // key: the group name within the task, e.g. "complete/Microwave"
  std::vector<std::string> templates;
};

std::vector<Group> read_groups(std::string_view text, const std::string& name) {
  const JsonValue doc = JsonValue::parse(text, name);
  if (!doc.is(JsonValue::Type::kObject)) throw Error(name + ": byte 0: expected an object of tasks");
  std::vector<Group> out;
  for (const auto& [task, variants] : doc.object()) {
    if (!variants.is(JsonValue::Type::kObject))
      throw Error(name + ": byte " + std::to_string(variants.offset()) +
                  ": expected an object of template lists for task " + task);
    for (const auto& [key, list] : variants.object()) {
      if (!list.is(JsonValue::Type::kArray))
        throw Error(name + ": byte " + std::to_string(list.offset()) + ": expected an array of templates for " + task +
                    "/" + key);
      Group g{task, key, {}};
      for (const auto& t : list.array()) {
        if (!t.is(JsonValue::Type::kString))
          throw Error(name + ": byte " + std::to_string(t.offset()) + ": expected a template string");
        g.templates.push_back(t.string());
      }
      out.push_back(std::move(g));
    }
  }
  return out;
}

// A filling before its pointer targets are found (only the kept fillings need them).
struct Filling {
  std::string text;
  int task;
  std::string object, subject;
};

// Every filling of one template.
std::vector<Filling> fill(const Group& g, const std::string& tmpl, const Kinds& k, const models::GoalVocabulary& v) {
  std::vector<Filling> out;
  auto ex = [&](std::string text, int task, const std::string& object, const std::string& subject) {
    out.push_back({std::move(text), task, object, subject});
  };
  const bool has = replace_word(tmpl, "obj", "#") != tmpl, has1 = tmpl.find("obj1") != std::string::npos,
             has2 = tmpl.find("obj2") != std::string::npos;
  if (g.task == "picknplace") {
    for (const auto& a : k.pickupable)
      for (const auto& b : k.receptacle)
        if (a != b) ex(replace_word(replace_word(tmpl, "obj1", v.types.at(a)), "obj2", v.types.at(b)), kPlace, a, b);
  } else if (g.task == "object_delivery") {
    const std::string implied = g.key.rfind("implicit/", 0) == 0 ? label_of(g.key.substr(9)) : "";
    if (has) {
      for (const auto& a : implied.empty() ? k.pickupable : std::vector<std::string>{implied})
        if (v.types.count(a)) ex(replace_word(tmpl, "obj", v.types.at(a)), kDeliver, a, "hand");
    } else {
      ex(tmpl, kDeliver, implied, "hand");  // "I want/need some wine.": pointed only if a word names the type
    }
  } else if (g.task == "cook") {
    const std::string appliance = label_of(g.key.substr(g.key.find('/') + 1));
    if (has2)
      for (const auto& a : k.cookable) ex(replace_word(tmpl, "obj2", v.types.at(a)), kCook, a, appliance);
    else
      ex(tmpl, kCook, "", appliance);
  } else if (g.task == "clean") {
    if (has2)
      for (const auto& a : k.cleanable) ex(replace_word(tmpl, "obj2", v.types.at(a)), kClean, a, "sink");
    else
      ex(tmpl, kClean, "", "sink");
  } else if (g.task == "cut") {
    if (has1)
      for (const auto& a : k.sliceable) ex(replace_word(tmpl, "obj1", v.types.at(a)), kCut, a, "knife");
    else
      ex(tmpl, kCut, "", "knife");
  } else {
    throw Error("goal data: unknown task \"" + g.task + "\" in the templates");
  }
  return out;
}

void add_templates(GoalDataset& d, const std::vector<Group>& groups, const Kinds& k, const GoalDataOptions& o,
                   Rng& rng) {
  for (const auto& g : groups) {
    std::set<std::string> seen;  // identical templates (some lists repeat one) count once
    int index = 0;
    for (const auto& t : g.templates) {
      if (!seen.insert(t).second) continue;
      ++d.templates;
      const bool held_out = o.hold_out_every > 0 && index++ % o.hold_out_every == o.hold_out_every - 1;
      d.held_out_templates += held_out;
      std::vector<Filling> all = fill(g, t, k, d.vocabulary);
      rng.shuffle(all);
      const size_t take = static_cast<size_t>(held_out ? o.test_fillings_per_template : o.fillings_per_template);
      if (all.size() > take) all.resize(take);
      for (auto& f : all)
        (held_out ? d.test : d.train)
            .push_back(
                make_example(d.vocabulary, std::move(f.text), f.task, f.object, f.subject, g.task + "/" + g.key));
    }
  }
}

}  // namespace

// ---- the phrasing grammar ----
namespace {

struct TaskGrammar {
  std::vector<std::string> verbs, adjectives;
  std::vector<std::pair<std::string, std::vector<std::string>>> lists;  // "patterns", "named", ... -> patterns
  struct Result {
    std::string text, object, point;  // point: the word that names the food
  };
  std::vector<Result> results;
};

struct Grammar {
  std::vector<std::string> determiners, prefixes, suffixes, rooms, foods;
  std::map<std::string, TaskGrammar> tasks;
  std::map<std::string, std::vector<std::string>> modifiers;  // per task: where the object is, what is on it
};

std::vector<std::string> strings_at(const JsonValue& obj, const char* key, const std::string& name, bool required) {
  std::vector<std::string> out;
  const JsonValue* a = obj.find(key);
  if (a == nullptr) {
    if (required) throw Error(name + ": byte " + std::to_string(obj.offset()) + ": expected an array \"" + key + "\"");
    return out;
  }
  if (!a->is(JsonValue::Type::kArray))
    throw Error(name + ": byte " + std::to_string(a->offset()) + ": expected an array \"" + key + "\"");
  for (const auto& s : a->array()) {
    if (!s.is(JsonValue::Type::kString))
      throw Error(name + ": byte " + std::to_string(s.offset()) + ": expected a string in \"" + key + "\"");
    out.push_back(s.string());
  }
  return out;
}

TaskGrammar read_task_grammar(const JsonValue& t, const std::string& name) {
  TaskGrammar g;
  g.verbs = strings_at(t, "verbs", name, true);
  g.adjectives = strings_at(t, "adjectives", name, false);
  for (const char* list : {"patterns", "named", "unnamed", "no_object"}) {
    auto p = strings_at(t, list, name, false);
    if (!p.empty()) g.lists.emplace_back(list, std::move(p));
  }
  if (const JsonValue* r = t.find("results"); r != nullptr && r->is(JsonValue::Type::kArray))
    for (const auto& e : r->array()) {
      const JsonValue* text = e.find("text");
      const JsonValue* object = e.find("object");
      const JsonValue* point = e.find("point");
      for (const JsonValue* f : {text, object, point})
        if (f == nullptr || !f->is(JsonValue::Type::kString))
          throw Error(name + ": byte " + std::to_string(e.offset()) +
                      ": expected a result {\"text\", \"object\", \"point\"}");
      g.results.push_back({text->string(), object->string(), point->string()});
    }
  if (g.lists.empty() && g.results.empty())
    throw Error(name + ": byte " + std::to_string(t.offset()) + ": a task with no patterns");
  return g;
}

Grammar read_grammar(std::string_view text, const std::string& name) {
  const JsonValue doc = JsonValue::parse(text, name);
  if (!doc.is(JsonValue::Type::kObject)) throw Error(name + ": byte 0: expected an object");
  Grammar g;
  g.determiners = strings_at(doc, "determiners", name, true);
  g.prefixes = strings_at(doc, "prefixes", name, true);
  g.suffixes = strings_at(doc, "suffixes", name, true);
  g.rooms = strings_at(doc, "rooms", name, false);
  g.foods = strings_at(doc, "foods", name, false);
  if (const JsonValue* m = doc.find("modifiers"); m != nullptr && m->is(JsonValue::Type::kObject))
    for (const auto& [task, list] : m->object()) g.modifiers[task] = strings_at(*m, task.c_str(), name, true);
  const JsonValue* tasks = doc.find("tasks");
  if (tasks == nullptr || !tasks->is(JsonValue::Type::kObject))
    throw Error(name + ": byte 0: expected an object \"tasks\"");
  for (const auto& [task, t] : tasks->object()) {
    if (std::find(models::goal_task_names().begin(), models::goal_task_names().end(), task) ==
        models::goal_task_names().end())
      throw Error(name + ": byte " + std::to_string(t.offset()) + ": unknown task \"" + task + "\"");
    g.tasks[task] = read_task_grammar(t, name);
  }
  return g;
}

template <class T>
const T& pick(const std::vector<T>& v, Rng& rng) {
  return v[rng.below(v.size())];
}

// The words for a type: its name, or now and then an everyday word the lexicon maps onto it.
std::string words_for(const std::string& label, const models::GoalVocabulary& v, double lexicon_rate, Rng& rng) {
  std::vector<std::string> everyday;
  for (const auto& [word, l] : v.lexicon)
    if (l == label) everyday.push_back(word);
  if (!everyday.empty() && rng.uniform_double() < lexicon_rate) return pick(everyday, rng);
  return v.types.at(label);
}

// A pattern expanded: the text and the token indices of the words put in for the object and
// the subject.
struct Expansion {
  std::string text;
  std::vector<int> object_words, subject_words;
};

bool starts_with_vowel_sound(const std::string& s) {
  size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return i < s.size() && std::string("aeio").find(s[i]) != std::string::npos;
}

// Fills the placeholders left to right ({obj} -> object words, {rec}/{app}/{tool} -> subject
// words), turning "a" into "an" before a vowel and collapsing the spaces an empty determiner or
// adjective leaves.
Expansion expand(const std::string& pattern, const std::map<std::string, std::string>& with) {
  Expansion e;
  size_t i = 0;
  while (i < pattern.size()) {
    const size_t open = pattern.find('{', i);
    e.text += pattern.substr(i, open == std::string::npos ? std::string::npos : open - i);
    if (open == std::string::npos) break;
    const size_t close = pattern.find('}', open);
    const std::string key = pattern.substr(open, close - open + 1);
    std::string value = with.count(key) ? with.at(key) : "";
    if (key == "{det}" && value == "a" && (close + 1 < pattern.size())) {
      const std::string rest = pattern.substr(close + 1);
      std::string next = rest.rfind(" {adj}", 0) == 0   ? with.at("{adj}")
                         : rest.rfind(" {obj}", 0) == 0 ? with.at("{obj}")
                                                        : "";
      if (next.empty() && rest.rfind(" {adj}", 0) == 0) next = with.at("{obj}");
      if (starts_with_vowel_sound(next)) value = "an";
    }
    const size_t before = models::tokenize(e.text).size();
    e.text += value;
    const size_t after = models::tokenize(e.text).size();
    auto& words = key == "{obj}" ? e.object_words : e.subject_words;
    if (key == "{obj}" || key == "{rec}" || key == "{app}" || key == "{tool}")
      for (size_t w = before; w < after; ++w) words.push_back(static_cast<int>(w));
    i = close + 1;
  }
  std::string out;
  for (char c : e.text)
    if (!(c == ' ' && (out.empty() || out.back() == ' '))) out.push_back(c);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  e.text = out;  // the tokens and their indices do not change with spaces
  return e;
}

// A letter dropped, doubled, replaced or swapped with its neighbour, in one word of four
// letters or more (never across a word boundary, so the token positions stay).
std::string with_typo(const std::string& s, Rng& rng) {
  std::vector<size_t> starts;
  for (size_t i = 0; i < s.size(); ++i)
    if (std::isalpha(static_cast<unsigned char>(s[i])) &&
        (i == 0 || !std::isalpha(static_cast<unsigned char>(s[i - 1])))) {
      size_t e = i;
      while (e < s.size() && std::isalpha(static_cast<unsigned char>(s[e]))) ++e;
      if (e - i >= 4) starts.push_back(i);
    }
  if (starts.empty()) return s;
  const size_t b = pick(starts, rng);
  size_t e = b;
  while (e < s.size() && std::isalpha(static_cast<unsigned char>(s[e]))) ++e;
  const size_t at = b + 1 + rng.below(e - b - 2);  // an inner letter
  std::string out = s;
  switch (rng.below(4)) {
    case 0: out.erase(at, 1); break;
    case 1: out.insert(at, 1, out[at]); break;
    case 2: out[at] = static_cast<char>('a' + rng.below(26)); break;
    default: std::swap(out[at], out[at + 1]); break;
  }
  return out;
}

const std::set<std::string>& imperative_openers() {
  static const std::set<std::string> words = {
      "bake",  "boil", "bring", "carry", "chop",  "clean", "crack", "cut",  "fetch",    "find", "fire",
      "fry",   "get",  "give",  "go",    "grab",  "hand",  "heat",  "help", "make",     "move", "open",
      "pass",  "pick", "place", "poach", "pop",   "put",   "roast", "run",  "scramble", "set",  "slice",
      "stick", "take", "throw", "tidy",  "toast", "toss",  "turn",  "use",  "wash"};
  return words;
}

// Politeness around an imperative ("could you ... please"); wishes, states and questions are
// complete as written (goal_phrasings.json's rules). Returns how many tokens went in front.
size_t dress(Expansion& e, const std::string& pattern, const Grammar& g, Rng& rng) {
  const auto first = models::tokenize(pattern);
  const bool imperative = pattern.rfind("{verb}", 0) == 0 || (!first.empty() && imperative_openers().count(first[0]));
  size_t shift = 0;
  if (imperative) {
    const std::string prefix = pick(g.prefixes, rng);
    std::string suffix = pick(g.suffixes, rng);
    const auto words = models::tokenize(e.text);
    if (suffix == "for me" &&
        std::any_of(words.begin(), words.end(), [](const std::string& w) { return w == "me" || w == "my"; }))
      suffix.clear();
    if (!prefix.empty()) e.text = prefix + " " + e.text, shift = models::tokenize(prefix).size();
    if (!suffix.empty()) e.text += (rng.below(2) ? ", " : " ") + suffix;
  }
  const bool question =
      !first.empty() &&
      std::set<std::string>{"can", "could", "would", "will", "may", "is", "where", "have", "do"}.count(first[0]);
  static const char* const kEnds[] = {".", "", "!", "."};
  e.text += question && rng.below(4) ? "?" : kEnds[rng.below(4)];
  if (!e.text.empty() && rng.below(2))
    e.text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(e.text[0])));
  for (auto* words : {&e.object_words, &e.subject_words})
    for (int& w : *words) w += static_cast<int>(shift);
  return shift;
}

struct Fillers {
  std::vector<std::string> objects;                         // labels
  std::vector<std::pair<std::string, std::string>> things;  // {app} or {tool}: words, label
};

Fillers fillers_for(const std::string& task, const Kinds& k, const models::GoalVocabulary& v) {
  Fillers f;
  if (task == "clean") f.objects = k.cleanable;
  if (task == "cut") f.objects = k.sliceable, f.things = {{"knife", "knife"}, {"butter knife", "butterknife"}};
  if (task == "pick_and_place" || task == "delivery") f.objects = k.pickupable;
  if (task == "cook") {
    f.objects = k.cookable;
    f.things = {{"microwave", "microwave"},      {"stove", "stoveburner"},
                {"stove burner", "stoveburner"}, {"burner", "stoveburner"},
                {"toaster", "toaster"},          {"pan", "pan"},
                {"frying pan", "pan"},           {"pot", "pot"}};
  }
  f.objects.erase(
      std::remove_if(f.objects.begin(), f.objects.end(), [&](const std::string& l) { return !v.types.count(l); }),
      f.objects.end());
  return f;
}

bool has(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

// The word right before "{det} {x}" in a pattern ("in", "on", ...), or "".
std::string word_before(const std::string& pattern, const std::string& slot) {
  const size_t at = pattern.find("{det} " + slot);
  if (at == std::string::npos || at < 2) return "";
  const auto words = models::tokenize(pattern.substr(0, at));
  return words.empty() ? "" : words.back();
}

// The appliances and vessels that fit a cook pattern and an object (goal_phrasings.json's rules).
std::vector<std::pair<std::string, std::string>> cook_things(const std::string& pattern, const std::string& object,
                                                             const Fillers& f) {
  auto keep = [&](std::initializer_list<const char*> labels_or_words) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& t : f.things)
      for (const char* w : labels_or_words)
        if (t.first == w) out.push_back(t);
    return out;
  };
  const std::string outside = [&] {
    std::string p = pattern;
    p.replace(p.find("{app}"), 5, "");
    return p;
  }();
  std::vector<std::pair<std::string, std::string>> out =
      has(pattern, "open {det} {app}")                                         ? keep({"microwave"})
      : has(outside, "stove") || has(outside, "burner") || has(outside, "hob") ? keep({"pan", "frying pan", "pot"})
      : has(pattern, "turn it on") || has(pattern, "switch it on") || has(pattern, "turn {det} {app} on") ||
              has(pattern, "fire up {det} {app}")
          ? keep({"microwave", "toaster", "stove", "stove burner", "burner"})
          : f.things;
  const std::string before = word_before(pattern, "{app}");
  auto drop = [&](std::initializer_list<const char*> words) {
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](const auto& t) {
                               return std::any_of(words.begin(), words.end(),
                                                  [&](const char* w) { return t.first == w; });
                             }),
              out.end());
  };
  if (before == "in" || before == "into") drop({"stove", "stove burner", "burner"});
  if (before == "on" || before == "onto") drop({"microwave", "toaster", "pot"});
  if (object != "bread") drop({"toaster"});
  if (object == "bread") drop({"pot"});
  return out;
}

// The receptacles a pick-and-place pattern allows for an object.
std::vector<std::string> receptacles_for(const std::string& pattern, const std::string& object, const Kinds& k,
                                         const models::GoalVocabulary& v) {
  static const std::set<std::string> containers = {
      "bathtub", "bathtubbasin", "bowl",       "box",           "cabinet",   "coffeemachine", "cup",
      "drawer",  "fridge",       "garbagecan", "laundryhamper", "microwave", "mug",           "pan",
      "pot",     "safe",         "sink",       "sinkbasin",     "toaster",   "toilet"};
  static const std::set<std::string> surfaces = {"armchair",    "bed",         "coffeetable", "countertop",
                                                 "desk",        "diningtable", "dresser",     "handtowelholder",
                                                 "ottoman",     "pan",         "plate",       "shelf",
                                                 "sidetable",   "sofa",        "stoveburner", "toiletpaperhanger",
                                                 "towelholder", "tvstand"};
  static const std::set<std::string> openable = {"box", "cabinet", "drawer", "fridge", "microwave", "safe"};
  const auto c = k.compatible.find(object);
  std::vector<std::string> out = c != k.compatible.end() && !c->second.empty() ? c->second : k.receptacle;
  const std::string before = word_before(pattern, "{rec}");
  const bool opens = has(pattern, "open {det} {rec}") || has(pattern, "close it");
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](const std::string& l) {
                             if (!v.types.count(l) || l == object) return true;
                             if (opens && !openable.count(l)) return true;
                             if ((before == "in" || before == "into" || before == "inside") && !containers.count(l))
                               return true;
                             return (before == "on" || before == "onto") && !surfaces.count(l);
                           }),
            out.end());
  return out;
}

std::string verb_for(const std::string& pattern, const TaskGrammar& tg, Rng& rng) {
  const bool pronoun_after = has(pattern, "{verb} me") || has(pattern, "{verb} it");
  for (int tries = 0; tries < 20; ++tries) {
    const std::string& v = pick(tg.verbs, rng);
    if (!pronoun_after || v.find(' ') == std::string::npos) return v;
  }
  return tg.verbs.front();
}

GoalExample from_expansion(const models::GoalVocabulary& v, Expansion e, int task, const std::string& group) {
  GoalExample x;
  const auto tokens = models::tokenize(e.text);
  x.text = std::move(e.text);
  x.task = task;
  x.object_words = std::move(e.object_words);
  if (task == kCook || task == kCut || task == kPlace) x.subject_words = std::move(e.subject_words);
  auto named = [&](size_t i) { return v.type_at(tokens, i); };
  x.goal = models::decode_goal(v, task, x.object_words.empty() ? -1 : x.object_words.front(),
                               x.subject_words.empty() ? -1 : x.subject_words.front(), tokens.size(), named);
  x.group = group;
  return x;
}

// A result sentence ("i'd love some toast"): the object is its `point` word.
GoalExample phrase_result(const TaskGrammar::Result& res, int task, const Grammar& g, const models::GoalVocabulary& v,
                          Rng& rng) {
  Expansion e{res.text, {}, {}};
  const auto tokens = models::tokenize(res.text);
  for (size_t i = 0; i < tokens.size(); ++i)
    if (tokens[i] == res.point) e.object_words.push_back(static_cast<int>(i));
  dress(e, res.text, g, rng);
  return from_expansion(v, std::move(e), task, "phrasing/results");
}

GoalExample phrase(const std::string& task, const TaskGrammar& tg, const Grammar& g, const Fillers& f, const Kinds& k,
                   const models::GoalVocabulary& v, const GoalDataOptions& o, Rng& rng) {
  const int t = static_cast<int>(std::find(models::goal_task_names().begin(), models::goal_task_names().end(), task) -
                                 models::goal_task_names().begin());
  size_t total = tg.results.size();
  for (const auto& [kind, list] : tg.lists) total += list.size();
  size_t r = rng.below(total);
  if (r < tg.results.size()) return phrase_result(tg.results[r], t, g, v, rng);
  r -= tg.results.size();
  const std::string* pattern = nullptr;
  std::string kind;
  for (const auto& [name, list] : tg.lists) {
    if (r < list.size()) {
      pattern = &list[r], kind = name;
      break;
    }
    r -= list.size();
  }
  const std::string object = kind == "no_object" || f.objects.empty() ? "" : pick(f.objects, rng);
  std::string det = pick(g.determiners, rng);
  if (det == "those" || det == "these") det = "the";  // the names are singular
  std::map<std::string, std::string> with = {
      {"{verb}", verb_for(*pattern, tg, rng)},
      {"{det}", det},
      {"{adj}", tg.adjectives.empty() || rng.below(2) ? "" : pick(tg.adjectives, rng)}};
  const double lexicon_rate =
      task == "cook" || task == "cut" ? 0.0 : o.lexicon_word_rate;  // "slice the omelette" is no sentence
  std::string with_modifier = *pattern;  // now and then, where the object is or what is on it ("... from the shelf")
  if (const auto m = g.modifiers.find(task); m != g.modifiers.end() && !m->second.empty() && has(*pattern, "{obj}") &&
                                             rng.uniform_double() < o.modifier_rate) {
    with_modifier.replace(with_modifier.find("{obj}"), 5, "{obj} " + pick(m->second, rng));
    with["{place}"] = v.types.at(pick(k.receptacle, rng));
    with["{room}"] = g.rooms.empty() ? "kitchen" : pick(g.rooms, rng);
    with["{food}"] = g.foods.empty() ? "egg" : pick(g.foods, rng);
  }
  if (!object.empty()) with["{obj}"] = words_for(object, v, lexicon_rate, rng);
  if (task == "pick_and_place") {
    const auto options = receptacles_for(*pattern, object, k, v);
    with["{rec}"] = words_for(options.empty() ? "countertop" : pick(options, rng), v, o.lexicon_word_rate, rng);
  } else if (has(*pattern, "{app}") || has(*pattern, "{tool}")) {
    auto things = task == "cook" ? cook_things(*pattern, object, f) : f.things;
    if (things.empty()) things = f.things;
    with["{app}"] = with["{tool}"] = pick(things, rng).first;
  }
  Expansion e = expand(with_modifier, with);
  dress(e, *pattern, g, rng);
  GoalExample x = from_expansion(v, std::move(e), t, "phrasing/" + task);
  if (rng.uniform_double() < o.typo_rate)
    x.text = with_typo(x.text, rng);  // the targets stay: a typo keeps the word count
  return x;
}

void add_phrasings(GoalDataset& d, const Grammar& g, const Kinds& k, const GoalDataOptions& o, Rng& rng) {
  for (const auto& [task, tg] : g.tasks) {
    const Fillers f = fillers_for(task, k, d.vocabulary);
    std::set<std::string> seen;
    for (int n = 0, tries = 0; n < o.phrasings_per_task && tries < 20 * o.phrasings_per_task; ++tries) {
      GoalExample e = phrase(task, tg, g, f, k, d.vocabulary, o, rng);
      if (!seen.insert(e.text).second) continue;
      d.train.push_back(std::move(e));
      ++n, ++d.phrasings;
    }
  }
}

}  // namespace

GoalDataset make_goal_dataset(const GoalSources& src, const GoalDataOptions& o) {
  const Kinds kinds = src.object_types.empty() ? builtin_kinds() : read_kinds(src.object_types);
  GoalDataset d;
  d.vocabulary = make_vocabulary(kinds, src);
  Rng rng(o.seed);
  // Without the SGL templates, the cut templates alone (the embedded default's parser).
  std::vector<Group> groups = src.sgl_templates.empty()
                                  ? std::vector<Group>{}
                                  : read_groups(read_whole_file(src.sgl_templates), src.sgl_templates.string());
  const auto cuts = src.cut_templates.empty()
                        ? read_groups(builtin_cut_templates(), "cut_templates.json (built in)")
                        : read_groups(read_whole_file(src.cut_templates), src.cut_templates.string());
  groups.insert(groups.end(), cuts.begin(), cuts.end());
  add_templates(d, groups, kinds, o, rng);
  if (o.phrasings_per_task > 0) {
    const bool own = !src.phrasings.empty();
    const Grammar g = read_grammar(own ? read_whole_file(src.phrasings) : std::string(builtin_goal_phrasings()),
                                   own ? src.phrasings.string() : "goal_phrasings.json (built in)");
    add_phrasings(d, g, kinds, o, rng);
  }
  return d;
}

}  // namespace gnnav::train
