#pragma once
// From the goal parser's answers to a goal. The model (goal_model.h) gives a task and, for the
// object and the subject slot, the word it points at (or none). This turns them into the Symbolic
// Goal Learning form, the same way in training (accuracy) and on the robot:
//
//   action   clean, cook, cut for those tasks; contain for pick_and_place and delivery
//   object   the type the pointed word names (type_at), or "unknown" when no word is pointed at
//   subject  delivery: hand. clean: the household default (the sink). pick_and_place: the type
//            the pointed word names if it can hold things, else unknown. cook and cut: the
//            pointed type if it can do the task (subjects), else the household default for
//            (action, object) (bread -> toaster, egg -> pan, cut -> knife;
//            train/data/goal_subject_defaults.tsv), else unknown.
//
// A pointed word names a type (type_at) by, in this order: the longest run of up to three words
// around it that spells a type's label ("butter knife" -> butterknife); the word or its singular
// ("potatoes" -> potato) as a label, or a multi-word entry of the lexicon ("frying pan" -> pan);
// the lexicon of everyday words ("phone" -> cellphone); a word
// one edit from a label or a lexicon word ("tomatoe" -> tomato). The runtime adds a last step,
// the type nearest in GloVe (runtime/goal_parser.h), so an unseen noun still maps.
#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::models {

struct GoalDefault {
  std::string action, object, subject;  // object "*" stands for any object
};

struct GoalVocabulary {
  std::map<std::string, std::string> types;    // label -> its words: "butterknife" -> "butter knife"
  std::map<std::string, std::string> lexicon;  // everyday word -> label: "phone" -> "cellphone"
  std::vector<GoalDefault> defaults;           // the first row that matches wins
  // Per action, the types that can be its subject (cook: the appliances and vessels; cut: the
  // knives; contain: the receptacles); a pointed subject outside them is not the subject (the
  // bowl in "slice the apple in the bowl" is where the apple is), and the default stands.
  std::map<std::string, std::vector<std::string>> subjects;
  std::vector<std::string> spellings;          // every label and lexicon word, sorted (index())
  std::map<std::string, std::string> phrases;  // a multi-word lexicon entry without its spaces -> label (index())

  // Fills `spellings` (type_at's typing-error step); from_json calls it.
  void index();
  // The type label the word at `i` names, or "" when none does (see the header).
  std::string type_at(const std::vector<std::string>& tokens, size_t i) const;
  // The household default subject, or "" when no row matches.
  std::string default_subject(const std::string& action, const std::string& object) const;
  // Whether `type` can be the action's subject (true when the action lists none).
  bool can_be_subject(const std::string& action, const std::string& type) const;

  std::string to_json() const;
  static GoalVocabulary from_json(std::string_view json, const std::string& name);  // throws gnnav::Error
};

// The goal for a task index (goal_task_names()) and the pointed words (-1: none) of a sentence
// of `words` words; `named` returns the type a word names ("" for none: the slot becomes
// unknown or its default). Cooking on the stove, a pan or pot the sentence names is the
// subject, not the burner under it ("put it in the pan and turn the stove burner on": pan).
template <class Named>
std::array<std::string, 3> decode_goal(const GoalVocabulary& v, int task, int object_word, int subject_word,
                                       size_t words, Named&& named) {
  static const char* const kActions[] = {"clean", "cook", "cut", "contain", "contain"};
  const std::string action = kActions[task];
  auto type_or = [&](int word, const std::string& otherwise) {
    if (word < 0) return otherwise;
    const std::string t = named(static_cast<size_t>(word));
    return t.empty() ? std::string("unknown") : t;
  };
  const std::string object = type_or(object_word, "unknown");
  std::string subject;
  if (task == 4) {
    subject = "hand";
  } else if (task == 0) {
    subject = v.default_subject(action, object);
  } else {
    const std::string pointed = subject_word >= 0 ? type_or(subject_word, "unknown") : "";
    subject = !pointed.empty() && v.can_be_subject(action, pointed) ? pointed
              : task == 3                                           ? "unknown"
                                                                    : v.default_subject(action, object);
  }
  if (task == 1 && subject == "stoveburner")
    for (size_t i = 0; i < words; ++i)
      if (const std::string t = named(i); t == "pan" || t == "pot") subject = t;
  if (subject.empty()) subject = "unknown";
  return {action, object, subject};
}

// The one word of `known` one edit from `word` (a letter inserted, dropped or replaced, or two
// neighbours swapped; for a word of three letters only a swap: "mgu" -> mug); "" when none or
// several are, or the word is shorter.
std::string one_edit_neighbour(std::string_view word, const std::vector<std::string>& known);

}  // namespace gnnav::models
