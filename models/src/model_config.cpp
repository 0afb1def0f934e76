#include "gnnav/models/model_config.h"

#include <cmath>

#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::models {

const char* features_name(ModelConfig::Features f) {
  switch (f) {
    case ModelConfig::Features::kGlove: return "glove";
    case ModelConfig::Features::kLearned: return "learned";
    case ModelConfig::Features::kGloveAndLearned: return "glove+learned";
  }
  return "?";
}

int ModelConfig::input_dim() const { return (uses_glove() ? glove_dim : 0) + (uses_learned() ? learned_dim : 0); }

int ModelConfig::output_dim() const {
  const GatLayerConfig& l = layers.back();
  return l.concat ? l.heads * l.channels : l.channels;
}

void ModelConfig::validate() const {
  auto bad = [](const std::string& what) { throw Error("model config: " + what); };
  if (layers.empty() || layers.size() > 8) bad("expected 1 to 8 GAT layers");
  for (const auto& l : layers)
    if (l.heads < 1 || l.heads > 64 || l.channels < 1 || l.channels > 4096)
      bad("heads must be 1-64 and channels 1-4096");
  if (glove_dim < 1 || glove_dim > 4096 || learned_dim < 1 || learned_dim > 4096) bad("feature widths must be 1-4096");
  if (uses_learned() && (num_nodes < 1 || num_nodes > 50'000'000)) bad("a learned embedding needs 1 to 50M nodes");
  if (!(feature_dropout >= 0 && feature_dropout < 1 && attention_dropout >= 0 && attention_dropout < 1))
    bad("dropout must be in [0, 1)");
  if (!(negative_slope >= 0 && negative_slope < 1)) bad("negative_slope must be in [0, 1)");
  if (predictor_hidden < 1 || predictor_hidden > 4096) bad("predictor_hidden must be 1-4096");
  if (support_hidden < 0 || support_hidden > 4096) bad("support_hidden must be 0 (no support head) to 4096");
  if (!(support_dropout >= 0 && support_dropout < 1)) bad("support_dropout must be in [0, 1)");
}

std::string ModelConfig::to_json() const {
  JsonWriter j(0);
  j.begin_object();
  j.field("features", features_name(features)).field("glove_dim", glove_dim).field("learned_dim", learned_dim);
  j.field("num_nodes", num_nodes);
  j.key("layers").begin_array();
  for (const auto& l : layers) {
    j.begin_object().field("heads", l.heads).field("channels", l.channels);
    j.field("concat", l.concat).field("elu", l.elu).end_object();
  }
  j.end_array();
  j.field("negative_slope", static_cast<double>(negative_slope));
  j.field("feature_dropout", static_cast<double>(feature_dropout));
  j.field("attention_dropout", static_cast<double>(attention_dropout));
  j.field("self_loops", self_loops);
  j.field("predictor", predictor == Predictor::kMlp ? "mlp" : "dot").field("predictor_hidden", predictor_hidden);
  if (support_hidden > 0) {  // files without a head stay as they were
    j.field("support_hidden", support_hidden).field("support_dropout", static_cast<double>(support_dropout));
  }
  j.end_object();
  return j.str();
}

ModelConfig ModelConfig::from_json(std::string_view json, const std::string& name) {
  const JsonValue v = JsonValue::parse(json, name);
  auto fail = [&](const JsonValue& at, const std::string& what) {
    throw Error(name + ": byte " + std::to_string(at.offset()) + ": model config: " + what);
  };
  if (!v.is(JsonValue::Type::kObject)) fail(v, "expected an object");
  ModelConfig c;
  auto num = [&](const char* key, auto& out) {
    const JsonValue* x = v.find(key);
    if (x == nullptr) fail(v, std::string("missing \"") + key + "\"");
    // Range first: converting an out-of-range double to an integer is undefined behaviour.
    if (!x->is(JsonValue::Type::kNumber) || !(std::abs(x->number()) <= 1e9))
      fail(*x, std::string("\"") + key + "\" must be a number of reasonable size");
    out = static_cast<std::remove_reference_t<decltype(out)>>(x->number());
  };
  auto str = [&](const char* key) -> const JsonValue& {
    const JsonValue* x = v.find(key);
    if (x == nullptr) fail(v, std::string("missing \"") + key + "\"");
    if (!x->is(JsonValue::Type::kString)) fail(*x, std::string("\"") + key + "\" must be a string");
    return *x;
  };
  const JsonValue& f = str("features");
  if (f.string() == "glove")
    c.features = Features::kGlove;
  else if (f.string() == "learned")
    c.features = Features::kLearned;
  else if (f.string() == "glove+learned")
    c.features = Features::kGloveAndLearned;
  else
    fail(f, "unknown features \"" + f.string() + "\"");
  num("glove_dim", c.glove_dim);
  num("learned_dim", c.learned_dim);
  num("num_nodes", c.num_nodes);
  num("negative_slope", c.negative_slope);
  num("feature_dropout", c.feature_dropout);
  num("attention_dropout", c.attention_dropout);
  num("predictor_hidden", c.predictor_hidden);
  if (v.find("support_hidden") != nullptr) num("support_hidden", c.support_hidden);
  if (v.find("support_dropout") != nullptr) num("support_dropout", c.support_dropout);
  const JsonValue& p = str("predictor");
  if (p.string() == "mlp")
    c.predictor = Predictor::kMlp;
  else if (p.string() == "dot")
    c.predictor = Predictor::kDot;
  else
    fail(p, "unknown predictor \"" + p.string() + "\"");
  const JsonValue* sl = v.find("self_loops");
  if (sl == nullptr || !sl->is(JsonValue::Type::kBool)) fail(v, "\"self_loops\" must be true or false");
  c.self_loops = sl->boolean();
  const JsonValue* layers = v.find("layers");
  if (layers == nullptr || !layers->is(JsonValue::Type::kArray)) fail(v, "\"layers\" must be an array");
  c.layers.clear();
  for (const JsonValue& l : layers->array()) {
    if (!l.is(JsonValue::Type::kObject)) fail(l, "a layer must be an object");
    GatLayerConfig g;
    const JsonValue *h = l.find("heads"), *ch = l.find("channels"), *cc = l.find("concat"), *e = l.find("elu");
    if (!h || !ch || !cc || !e || !h->is(JsonValue::Type::kNumber) || !ch->is(JsonValue::Type::kNumber) ||
        !cc->is(JsonValue::Type::kBool) || !e->is(JsonValue::Type::kBool))
      fail(l, "a layer needs numbers \"heads\", \"channels\" and booleans \"concat\", \"elu\"");
    if (!(std::abs(h->number()) <= 1e6 && std::abs(ch->number()) <= 1e6))
      fail(l, "a layer's heads and channels are out of range");
    g.heads = static_cast<int>(h->number());
    g.channels = static_cast<int>(ch->number());
    g.concat = cc->boolean();
    g.elu = e->boolean();
    c.layers.push_back(g);
  }
  try {
    c.validate();
  } catch (const Error& e) {
    fail(v, e.what());
  }
  return c;
}

}  // namespace gnnav::models
