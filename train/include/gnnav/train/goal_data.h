#pragma once
// Training data for the goal parser (models/goal_model.h): sentences with their task and the
// words that name the object and the subject.
//
// Two sources, both filled with AI2-THOR object names of the right kinds, written as words
// ("butter knife"), sometimes as an everyday word of the lexicon ("phone" for CellPhone):
//   - the Symbolic Goal Learning templates (sgl_templates.json: picknplace, object_delivery, cook,
//     clean) and the project's cut templates (train/data/cut_templates.json). Whole templates are
//     held out for the test set: in every (task, variant) group, every fifth template.
//   - the phrasing grammar (train/data/goal_phrasings.json): per task, verbs, adjectives and
//     patterns for how people ask (imperatives with and without "me", politeness, wishes,
//     states, result nouns, spelled-out steps, object-first order), with prefixes, suffixes,
//     determiners, phrases on where the object is or what is on it ("get me the book from the
//     shelf", "wash the fork i used for the eggs"), varied punctuation and, in a share of the
//     sentences, one typing error
//     (a letter dropped, doubled, replaced or swapped with its neighbour). Training only.
// The kinds come from AI2-THOR's object_types.csv when given (pickupable, receptacle and its
// compatible receptacles, sliceable, dirtyable), else from built-in lists. The goal of every
// sentence is what models::decode_goal makes of its task and pointed words, so the labels and
// the parser's decoding can never disagree.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/models/goal_vocabulary.h"

namespace gnnav::train {

struct GoalExample {
  std::string text;
  int task = 0;  // index into models::goal_task_names()
  // Token indices of the words that name the object and the subject (a slot named twice, as in
  // "grab the egg, put the egg in the pan", has both); empty: no word names it.
  std::vector<int> object_words, subject_words;
  std::array<std::string, 3> goal;  // action, object, subject (decode_goal of the above)
  std::string group;                // "cook/complete/Microwave", "phrasing/cut", ...
};

struct GoalDataOptions {
  int fillings_per_template = 40;       // training sentences per template (distinct fillings)
  int test_fillings_per_template = 20;  // test sentences per held-out template
  int hold_out_every = 5;               // every n-th template of a group is held out
  int phrasings_per_task = 3000;        // sentences from the phrasing grammar, per task
  double typo_rate = 0.1;               // share of phrasing sentences with one typing error
  double lexicon_word_rate = 0.3;       // share of fillings that use an everyday word for the type
  double modifier_rate = 0.33;          // share of phrasings with a phrase on where the object is ("from the shelf")
  uint64_t seed = 0;
};

// Where the data comes from; an empty path takes the built-in file (the ones in train/data,
// embedded), except sgl_templates (none) and object_types (the built-in kind lists).
struct GoalSources {
  std::filesystem::path sgl_templates, cut_templates, phrasings, lexicon, defaults, object_types;
};

struct GoalDataset {
  std::vector<GoalExample> train, test;
  models::GoalVocabulary vocabulary;
  int templates = 0, held_out_templates = 0, phrasings = 0;
};

// Throws gnnav::Error naming the file and position for malformed input.
GoalDataset make_goal_dataset(const GoalSources& sources, const GoalDataOptions& options = {});

// The built-in files (train/data, embedded).
std::string_view builtin_cut_templates();
std::string_view builtin_goal_phrasings();
std::string_view builtin_goal_lexicon();
std::string_view builtin_goal_defaults();

// The vocabulary's lexicon and defaults from their TSV files (word<TAB>type;
// action<TAB>object<TAB>subject; '#' comments).
std::map<std::string, std::string> parse_goal_lexicon(std::string_view text, const std::string& name);
std::vector<models::GoalDefault> parse_goal_defaults(std::string_view text, const std::string& name);

}  // namespace gnnav::train
