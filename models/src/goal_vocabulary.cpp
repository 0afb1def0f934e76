#include "gnnav/models/goal_vocabulary.h"

#include <algorithm>

#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::models {

namespace {

// Whether a and b are one insertion, deletion, substitution or neighbour swap apart.
bool one_edit(std::string_view a, std::string_view b) {
  if (a.size() > b.size()) return one_edit(b, a);
  if (b.size() - a.size() > 1) return false;
  size_t i = 0;
  while (i < a.size() && a[i] == b[i]) ++i;
  if (i == a.size()) return b.size() == a.size() + 1;
  if (a.size() == b.size()) {
    if (a.substr(i + 1) == b.substr(i + 1)) return true;
    return i + 1 < a.size() && a[i] == b[i + 1] && a[i + 1] == b[i] && a.substr(i + 2) == b.substr(i + 2);
  }
  return a.substr(i) == b.substr(i + 1);
}

std::vector<std::string> singulars(const std::string& w) {
  std::vector<std::string> out;
  const size_t n = w.size();
  if (n > 3 && w.compare(n - 3, 3, "ies") == 0) out.push_back(w.substr(0, n - 3) + "y");
  if (n > 2 && w.compare(n - 2, 2, "es") == 0) out.push_back(w.substr(0, n - 2));
  if (n > 1 && w.back() == 's') out.push_back(w.substr(0, n - 1));
  return out;
}

}  // namespace

// Whether b is a with two neighbouring letters swapped.
bool swapped(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  size_t i = 0;
  while (i < a.size() && a[i] == b[i]) ++i;
  return i + 1 < a.size() && a[i] == b[i + 1] && a[i + 1] == b[i] && a.substr(i + 2) == b.substr(i + 2);
}

std::string one_edit_neighbour(std::string_view word, const std::vector<std::string>& known) {
  if (word.size() < 3) return "";
  std::string found;
  for (const auto& k : known) {
    if (k.size() + 1 < word.size() || k.size() > word.size() + 1 || k == word) continue;
    if (word.size() == 3 ? !swapped(word, k) : !one_edit(word, k)) continue;
    if (!found.empty()) return "";  // ambiguous
    found = k;
  }
  return found;
}

std::string GoalVocabulary::type_at(const std::vector<std::string>& tokens, size_t i) const {
  if (i >= tokens.size()) return "";
  for (size_t len = std::min<size_t>(3, tokens.size()); len >= 2; --len)
    for (size_t a = i + 1 >= len ? i + 1 - len : 0; a <= i && a + len <= tokens.size(); ++a) {
      std::string joined;
      for (size_t k = a; k < a + len; ++k) joined += tokens[k];
      if (types.count(joined)) return joined;
      if (auto it = phrases.find(joined); it != phrases.end()) return it->second;
      for (const auto& s : singulars(joined))
        if (types.count(s)) return s;
    }
  const std::string& w = tokens[i];
  std::vector<std::string> forms = {w};
  for (auto& s : singulars(w)) forms.push_back(s);
  for (const auto& f : forms)
    if (types.count(f)) return f;
  for (const auto& f : forms)
    if (auto it = lexicon.find(f); it != lexicon.end()) return it->second;
  const std::string near = one_edit_neighbour(w, spellings);
  if (near.empty()) return "";
  if (auto it = lexicon.find(near); it != lexicon.end()) return it->second;
  return near;
}

void GoalVocabulary::index() {
  phrases.clear();
  for (const auto& [word, label] : lexicon)
    if (word.find(' ') != std::string::npos) {
      std::string joined;
      for (char c : word)
        if (c != ' ') joined.push_back(c);
      phrases[joined] = label;
    }
  spellings.clear();
  for (const auto& [label, words] : types) spellings.push_back(label);
  for (const auto& [word, label] : lexicon)
    if (word.find(' ') == std::string::npos) spellings.push_back(word);
  std::sort(spellings.begin(), spellings.end());
  spellings.erase(std::unique(spellings.begin(), spellings.end()), spellings.end());
}

bool GoalVocabulary::can_be_subject(const std::string& action, const std::string& type) const {
  const auto it = subjects.find(action);
  return it == subjects.end() || it->second.empty() ||
         std::find(it->second.begin(), it->second.end(), type) != it->second.end();
}

std::string GoalVocabulary::default_subject(const std::string& action, const std::string& object) const {
  for (const auto& d : defaults)
    if (d.action == action && (d.object == "*" || d.object == object)) return d.subject;
  return "";
}

std::string GoalVocabulary::to_json() const {
  JsonWriter j(0);
  j.begin_object().key("types").begin_object();
  for (const auto& [label, words] : types) j.field(label, words);
  j.end_object().key("lexicon").begin_object();
  for (const auto& [word, label] : lexicon) j.field(word, label);
  j.end_object().key("defaults").begin_array();
  for (const auto& d : defaults) j.begin_array().value(d.action).value(d.object).value(d.subject).end_array();
  j.end_array().key("subjects").begin_object();
  for (const auto& [action, list] : subjects) {
    j.key(action).begin_array();
    for (const auto& t : list) j.value(t);
    j.end_array();
  }
  j.end_object().end_object();
  return j.str();
}

GoalVocabulary GoalVocabulary::from_json(std::string_view json, const std::string& name) {
  const JsonValue v = JsonValue::parse(json, name);
  auto fail = [&](const JsonValue& at, const std::string& what) {
    throw Error(name + ": byte " + std::to_string(at.offset()) + ": expected " + what);
  };
  if (!v.is(JsonValue::Type::kObject)) fail(v, "an object of types, lexicon and defaults");
  GoalVocabulary out;
  for (const char* key : {"types", "lexicon"}) {
    const JsonValue* m = v.find(key);
    if (m == nullptr || !m->is(JsonValue::Type::kObject)) fail(v, std::string("an object \"") + key + "\"");
    for (const auto& [k, s] : m->object()) {
      if (!s.is(JsonValue::Type::kString)) fail(s, "a string");
      (std::string(key) == "types" ? out.types : out.lexicon)[k] = s.string();
    }
  }
  const JsonValue* d = v.find("defaults");
  if (d == nullptr || !d->is(JsonValue::Type::kArray)) fail(v, "an array \"defaults\"");
  for (const auto& row : d->array()) {
    if (!row.is(JsonValue::Type::kArray) || row.array().size() != 3) fail(row, "[action, object, subject]");
    for (const auto& s : row.array())
      if (!s.is(JsonValue::Type::kString)) fail(s, "a string");
    out.defaults.push_back({row.array()[0].string(), row.array()[1].string(), row.array()[2].string()});
  }
  if (const JsonValue* sub = v.find("subjects")) {
    if (!sub->is(JsonValue::Type::kObject)) fail(*sub, "an object \"subjects\"");
    for (const auto& [action, list] : sub->object()) {
      if (!list.is(JsonValue::Type::kArray)) fail(list, "an array of subject types");
      for (const auto& t : list.array()) {
        if (!t.is(JsonValue::Type::kString)) fail(t, "a string");
        out.subjects[action].push_back(t.string());
      }
    }
  }
  if (out.types.empty()) fail(v, "at least one type");
  out.index();
  return out;
}

}  // namespace gnnav::models
