#include "gnnav/names/named_holder.h"

#include <string>
#include <vector>

namespace gnnav::names {
namespace {

std::string last_word(const std::string& phrase) {
  const size_t space = phrase.rfind(' ');
  return space == std::string::npos ? phrase : phrase.substr(space + 1);
}

}  // namespace

NamedHolder::NamedHolder(const NameNormalizer& normalizer)
    : normalizer_(normalizer), senses_(std::vector<std::string>{}, normalizer) {
  const WordNet& wn = WordNet::instance();
  for (const char* kind : {"container", "holding_device", "supporting_structure"})
    if (const auto s = wn.noun_synsets(kind); !s.empty()) holding_.insert(s.front());
  // "support" has eleven senses; the holding ones are those that are physical objects (the
  // supporting structure and the device that bears the weight of another thing), not the aid.
  std::unordered_set<uint32_t> objects;
  if (const auto o = wn.noun_synsets("object"); !o.empty()) objects.insert(o.front());  // object.n.01
  for (uint32_t s : wn.noun_synsets("support"))
    if (wn.reaches(s, objects)) holding_.insert(s);
}

bool NamedHolder::is_holding_thing(const std::string& head) const {
  const uint32_t sense = senses_.sense_of(head);
  return sense != 0 && WordNet::instance().reaches(sense, holding_);
}

NamedHolder::Name NamedHolder::parse(std::string_view raw) const {
  Name n;
  n.canonical = normalizer_.canonical(raw);
  n.last = last_word(n.canonical);
  n.sense = n.canonical.empty() ? 0 : senses_.sense_of(n.canonical);
  return n;
}

bool NamedHolder::holder_modifier(const Name& holder, Name& modifier, bool& one_word) const {
  const size_t space = holder.canonical.rfind(' ');
  one_word = space == std::string::npos;
  // A one-word compound WordNet knows as a holding thing (bookshelf, not glassbottle); its head
  // is tested against each target's.
  if (one_word) return holder.sense != 0 && is_holding_thing(holder.canonical);
  if (!is_holding_thing(holder.last)) return false;
  modifier = parse(holder.canonical.substr(0, space));
  return true;
}

NamedHolder::Match NamedHolder::match(const Name& holder, const Name& modifier, bool one_word,
                                      const Name& target) const {
  if (target.canonical.empty() || target.canonical == holder.canonical) return Match::kNone;
  if (one_word) {  // the target's name, then a holding thing (book + shelf)
    const std::string& h = holder.canonical;
    const bool named = h.size() > target.last.size() + 2 && h.compare(0, target.last.size(), target.last) == 0 &&
                       is_holding_thing(h.substr(target.last.size()));
    return !named ? Match::kNone : target.last == target.canonical ? Match::kExact : Match::kHead;
  }
  if (modifier.canonical == target.canonical || (modifier.sense != 0 && modifier.sense == target.sense))
    return Match::kExact;
  // A holder for a kind of thing holds its particular kinds: a towel holder a hand towel, not a
  // hand towel holder any towel.
  return modifier.canonical == target.last ? Match::kHead : Match::kNone;
}

NamedHolder::Match NamedHolder::match(std::string_view holder, std::string_view target) const {
  const Name h = parse(holder);
  Name modifier;
  bool one_word = false;
  return holder_modifier(h, modifier, one_word) ? match(h, modifier, one_word, parse(target)) : Match::kNone;
}

std::vector<NamedHolder::Pair> NamedHolder::pairs(const std::vector<std::string>& names) const {
  std::vector<Name> parsed;
  parsed.reserve(names.size());
  for (const std::string& n : names) parsed.push_back(parse(n));
  std::vector<Pair> out;
  for (size_t h = 0; h < parsed.size(); ++h) {
    Name modifier;
    bool one_word = false;
    if (!holder_modifier(parsed[h], modifier, one_word)) continue;
    for (size_t t = 0; t < parsed.size(); ++t)
      if (const Match m = match(parsed[h], modifier, one_word, parsed[t]); m != Match::kNone) out.push_back({h, t, m});
  }
  return out;
}

}  // namespace gnnav::names
