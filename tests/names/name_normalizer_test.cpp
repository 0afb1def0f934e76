#include "gnnav/names/name_normalizer.h"

#include <gtest/gtest.h>
#include <wn.h>

#include <fstream>

#include "gnnav/common/error.h"
#include "gnnav/dataset/predicates.h"
#include "test_data.h"

namespace gnnav::dataset {
namespace {

TEST(CleanText, LowerCasesTrimsAndDropsPunctuation) {
  EXPECT_EQ(names::clean_text("  Cup "), "cup");
  EXPECT_EQ(names::clean_text("KNIFE."), "knife");
  EXPECT_EQ(names::clean_text("t.v."), "tv");
  EXPECT_EQ(names::clean_text("coffee   table!!"), "coffee table");
  EXPECT_EQ(names::clean_text("\"walk\""), "walk");
  EXPECT_EQ(names::clean_text("t-shirt"), "t-shirt");
  EXPECT_EQ(names::clean_text("men's shirt"), "men's shirt");
  EXPECT_EQ(names::clean_text("-edge-"), "edge");
  EXPECT_EQ(names::clean_text(" ... "), "");
  EXPECT_EQ(names::clean_text("tree_trunk"), "tree trunk");
}

TEST(CleanText, IsUnicodeAware) {
  EXPECT_EQ(names::clean_text("CAFÉ Table"), "café table");
  EXPECT_EQ(names::clean_text("ÉCLAIR"), "éclair");
  // Decomposed e + combining acute equals the composed form after NFKC.
  EXPECT_EQ(names::clean_text("cafe\xCC\x81"), "café");
  // Full-width letters fold to ASCII.
  EXPECT_EQ(names::clean_text("\xEF\xBC\xB4\xEF\xBC\xB6"), "tv");
  EXPECT_EQ(names::clean_text("ΣΚΎΛΟΣ"), "σκύλοσ");  // simple lower-casing, no final-sigma context
  EXPECT_EQ(names::clean_text("Кухня"), "кухня");
}

TEST(CleanText, SplitsCamelCaseTypeNames) {
  EXPECT_EQ(names::clean_text("CounterTop"), "counter top");
  EXPECT_EQ(names::clean_text("TVStand"), "tv stand");
  EXPECT_EQ(names::clean_text("StoveBurner"), "stove burner");
  EXPECT_EQ(names::clean_text("CD"), "cd");
  EXPECT_EQ(names::clean_text("iPhone"), "iphone");              // starts lower-case: left alone
  EXPECT_EQ(names::clean_text("Coffee Table"), "coffee table");  // has spaces: left alone
  EXPECT_EQ(names::clean_text("CounterTop", false), "countertop");
}

TEST(WordNetMorphology, Singularises) {
  const names::WordNet& wn = names::WordNet::instance();
  EXPECT_EQ(wn.singular("knives"), "knife");
  EXPECT_EQ(wn.singular("shoes"), "shoe");
  EXPECT_EQ(wn.singular("dishes"), "dish");
  EXPECT_EQ(wn.singular("leaves"), "leaf");
  EXPECT_EQ(wn.singular("women"), "woman");
  EXPECT_EQ(wn.singular("shelves"), "shelf");
  EXPECT_EQ(wn.singular("cables"), "cable");
  EXPECT_EQ(wn.singular("tree trunks"), "tree trunk");
  EXPECT_EQ(wn.singular("coffee cups"), "coffee cup");
  // Pluralia tantum and nouns already singular stay.
  EXPECT_EQ(wn.singular("glasses"), "glasses");
  EXPECT_EQ(wn.singular("pants"), "pants");
  EXPECT_EQ(wn.singular("species"), "species");
  EXPECT_EQ(wn.singular("bus"), "bus");
  EXPECT_EQ(wn.singular("glass"), "glass");
  EXPECT_EQ(wn.singular("french fries"), "french fries");
  EXPECT_EQ(wn.singular("café"), "café");
}

TEST(WordNetMorphology, JoinsCompoundsWordNetKnows) {
  const names::WordNet& wn = names::WordNet::instance();
  EXPECT_EQ(wn.join_compound("counter top"), "countertop");
  EXPECT_EQ(wn.join_compound("arm chair"), "armchair");
  EXPECT_EQ(wn.join_compound("house plant"), "houseplant");
  EXPECT_EQ(wn.join_compound("alarm clock"), "alarm clock");  // names::WordNet has "alarm_clock"
  EXPECT_EQ(wn.join_compound("garbage can"), "garbage can");
  EXPECT_EQ(wn.join_compound("coffee table"), "coffee table");
}

// Our in-memory morphy must agree with libwordnet's morphstr, the reference, on every word of
// the household sample's vocabulary and a list of hard cases.
TEST(WordNetMorphology, AgreesWithLibwordnetMorphstr) {
  setenv("WNSEARCHDIR", "/usr/share/wordnet", 0);
  ASSERT_EQ(wninit(), 0);
  std::vector<std::string> words = {
      "knives",   "mice",        "people",  "children",    "geese",       "teeth",        "feet",   "buses",
      "boxes",    "matches",     "dishes",  "glasses",     "species",     "series",       "leaves", "wolves",
      "cherries", "women",       "firemen", "gas",         "dress",       "lens",         "cactus", "cacti",
      "shoes",    "arms",        "fries",   "tree_trunks", "coffee_cups", "french_fries", "a",      "is",
      "cupfuls",  "countertops", "oxen",    "data",        "phenomena",   "pants"};
  std::ifstream f(std::string(GNNAV_SOURCE_DIR) + "/dataset/sample/household_relationships.json");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (size_t pos = 0; (pos = text.find("\"name\": \"", pos)) != std::string::npos;) {
    pos += 9;
    std::string w = names::clean_text(text.substr(pos, text.find('"', pos) - pos));
    std::replace(w.begin(), w.end(), ' ', '_');
    if (!w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; }))
      words.push_back(w);
  }
  const names::WordNet& wn = names::WordNet::instance();
  for (const std::string& w : words) {
    std::string buf = w;
    char* ref = morphstr(buf.data(), NOUN);
    std::string expected = ref != nullptr ? ref : "";
    std::string got = wn.base_form(w);
    // morphstr returns the word itself for some base forms; base_form returns "" for those.
    if (expected == w) expected.clear();
    EXPECT_EQ(got, expected) << "word '" << w << "'";
  }
}

TEST(NameNormalizer, AppliesAliasesBeforeAndAfterMorphology) {
  names::AliasTable aliases;
  aliases.load_text("television,tv,telly\nsofa,couch\ncountertop,counter\n# comment\nbook shelf\tbookshelf\n",
                    "inline");
  names::NameNormalizer n(&aliases, {});
  EXPECT_EQ(n.canonical("TV."), "television");
  EXPECT_EQ(n.canonical("Couches"), "sofa");             // singular first, then the alias
  EXPECT_EQ(n.canonical("Counter tops"), "countertop");  // singular, join, done
  EXPECT_EQ(n.canonical("Book  Shelf"), "bookshelf");    // TSV form: alias<TAB>category
  EXPECT_EQ(n.canonical("Knives"), "knife");
  EXPECT_EQ(n.canonical("CounterTop"), "countertop");
  EXPECT_EQ(n.canonical("ButterKnife"), "butter knife");
  EXPECT_EQ(n.canonical("!!!"), "");
  names::NameNormalizerOptions keep;
  keep.singularize = false;
  keep.join_compounds = false;
  names::NameNormalizer plain(nullptr, keep);
  EXPECT_EQ(plain.canonical("Knives"), "knives");
  EXPECT_EQ(plain.canonical("CounterTop"), "counter top");
}

TEST(AliasTable, ReportsMalformedLines) {
  names::AliasTable a;
  try {
    a.load_text("good,alias\n,orphan\n", "aliases.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("aliases.txt: line 2"), std::string::npos) << e.what();
  }
}

TEST(AliasTable, ReadsXuEtAlObjectAliases) {
  GNNAV_REQUIRE_SHARED("vg/object_alias.txt");
  names::AliasTable a;
  a.load(testing::shared_data() / "vg/object_alias.txt");
  EXPECT_GT(a.size(), 3000u);
  ASSERT_NE(a.lookup("knives"), nullptr);
  EXPECT_EQ(*a.lookup("knives"), "knife");
}

TEST(Predicates, NormaliseAndClassify) {
  names::AliasTable aliases;
  aliases.load_text("near,next to,beside\nabove,on top of\n", "inline", false);
  PredicateNormalizer p(&aliases);
  EXPECT_EQ(p.canonical("Next To"), "near");
  EXPECT_EQ(p.canonical("ON"), "on");
  EXPECT_EQ(p.canonical(" sitting  on "), "sitting on");
  auto spatial = PredicateSelection::parse("spatial", p);
  EXPECT_TRUE(spatial.counts("on"));
  EXPECT_TRUE(spatial.counts("near"));
  EXPECT_TRUE(spatial.counts(p.canonical("beside")));
  EXPECT_TRUE(spatial.counts("hanging on"));
  EXPECT_FALSE(spatial.counts("wearing"));
  EXPECT_FALSE(spatial.counts("has"));
  auto all = PredicateSelection::parse("all", p);
  EXPECT_TRUE(all.counts("wearing"));
  EXPECT_THROW(PredicateSelection::parse("/no/such/file", p), Error);
}

}  // namespace
}  // namespace gnnav::dataset
