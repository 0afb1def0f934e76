#include "gnnav/dataset/predicates.h"

#include <array>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/text_lines.h"

namespace gnnav::dataset {

namespace {
// Relations that place one object relative to another. Raw VG forms and the lemmatised VG150
// forms ("sit on", "hang from") are both listed; "on a"/"in a" are VG150 predicates too.
constexpr std::array<std::string_view, 78> kSpatial = {"on",
                                                       "in",
                                                       "near",
                                                       "next to",
                                                       "beside",
                                                       "by",
                                                       "under",
                                                       "below",
                                                       "beneath",
                                                       "underneath",
                                                       "above",
                                                       "over",
                                                       "behind",
                                                       "in front of",
                                                       "on front of",
                                                       "inside",
                                                       "inside of",
                                                       "in middle of",
                                                       "on top of",
                                                       "on side of",
                                                       "on bottom of",
                                                       "on edge of",
                                                       "at edge of",
                                                       "at",
                                                       "along",
                                                       "around",
                                                       "against",
                                                       "between",
                                                       "across",
                                                       "within",
                                                       "atop",
                                                       "on a",
                                                       "in a",
                                                       "be on",
                                                       "be in",
                                                       "sitting on",
                                                       "sitting in",
                                                       "sitting at",
                                                       "sitting next to",
                                                       "sitting under",
                                                       "sitting near",
                                                       "standing on",
                                                       "standing in",
                                                       "standing next to",
                                                       "standing near",
                                                       "standing by",
                                                       "hanging on",
                                                       "hanging from",
                                                       "hanging in",
                                                       "hanging above",
                                                       "hanging over",
                                                       "lying on",
                                                       "laying on",
                                                       "lying in",
                                                       "laying in",
                                                       "resting on",
                                                       "leaning on",
                                                       "leaning against",
                                                       "mounted on",
                                                       "attached to",
                                                       "placed on",
                                                       "parked on",
                                                       "parked in",
                                                       "stacked on",
                                                       "sit on",
                                                       "sit in",
                                                       "stand on",
                                                       "stand in",
                                                       "hang on",
                                                       "hang from",
                                                       "lay on",
                                                       "lie on",
                                                       "attach to",
                                                       "mount on",
                                                       "park on",
                                                       "lean on",
                                                       "rest on",
                                                       "on wall"};
constexpr auto kSupport = std::to_array<std::string_view>(
    {"on",          "in",         "inside",       "inside of",   "on top of",    "within",     "atop",
     "on a",        "in a",       "be on",        "be in",       "sitting on",   "sitting in", "standing on",
     "standing in", "hanging on", "hanging from", "hanging in",  "lying on",     "laying on",  "lying in",
     "laying in",   "resting on", "mounted on",   "attached to", "placed on",    "stacked on", "sit on",
     "sit in",      "stand on",   "stand in",     "hang on",     "hang from",    "lay on",     "lie on",
     "attach to",   "mount on",   "rest on",      "on wall",     "in middle of", "on edge of", "on side of",
     "on bottom of"});
}  // namespace

std::span<const std::string_view> default_spatial_predicates() { return kSpatial; }
std::span<const std::string_view> default_support_predicates() { return kSupport; }

std::string PredicateNormalizer::canonical(std::string_view raw) const {
  std::string s = names::clean_text(raw, /*split_camel_case=*/false);
  if (aliases_ != nullptr && !s.empty()) {
    if (const std::string* c = aliases_->lookup(s)) return *c;
  }
  return s;
}

PredicateSelection PredicateSelection::parse(const std::string& spec, const PredicateNormalizer& normalizer) {
  PredicateSelection sel;
  for (std::string_view p : kSpatial) sel.spatial_.insert(normalizer.canonical(p));
  if (spec == "spatial" || spec.empty()) {
    sel.mode_ = Mode::kSpatial;
  } else if (spec == "all") {
    sel.mode_ = Mode::kAll;
  } else {
    sel.mode_ = Mode::kFile;
    sel.file_ = spec;
    std::string text;
    try {
      text = read_whole_file(spec);
    } catch (const Error&) {
      throw Error("--predicates: expected 'spatial', 'all' or a readable file of predicates, got '" + spec + "'");
    }
    for_each_line(text, [&](std::string_view line, size_t) {
      if (line.empty() || line[0] == '#') return;
      std::string c = normalizer.canonical(line);
      if (!c.empty()) sel.chosen_.insert(c);
    });
    if (sel.chosen_.empty()) throw Error(spec + ": no predicates listed (one per line expected)");
  }
  return sel;
}

bool PredicateSelection::counts(const std::string& canonical) const {
  switch (mode_) {
    case Mode::kAll: return true;
    case Mode::kSpatial: return spatial_.count(canonical) > 0;
    case Mode::kFile: return chosen_.count(canonical) > 0;
  }
  return false;
}

std::string PredicateSelection::describe() const {
  switch (mode_) {
    case Mode::kAll: return "all";
    case Mode::kSpatial: return "spatial";
    case Mode::kFile: return "file:" + file_;
  }
  return "";
}

}  // namespace gnnav::dataset
