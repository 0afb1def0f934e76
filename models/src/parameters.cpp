#include "gnnav/models/parameters.h"

#include "gnnav/common/error.h"

namespace gnnav::models {

void ParameterLayout::add(std::string name, int rows, int cols) {
  tensors_.push_back(TensorSpec{std::move(name), rows, cols, total_});
  total_ += tensors_.back().size();
}

ParameterLayout ParameterLayout::for_config(const ModelConfig& c) {
  c.validate();
  ParameterLayout p;
  if (c.uses_learned()) p.add("embedding", c.num_nodes, c.learned_dim);
  int in = c.input_dim();
  for (size_t l = 0; l < c.layers.size(); ++l) {
    const GatLayerConfig& g = c.layers[l];
    const std::string pre = "gat." + std::to_string(l) + ".";
    p.add(pre + "lin.weight", in, g.heads * g.channels);
    p.add(pre + "att_src", g.heads, g.channels);
    p.add(pre + "att_dst", g.heads, g.channels);
    in = g.concat ? g.heads * g.channels : g.channels;
    p.add(pre + "bias", 1, in);
  }
  if (c.predictor == ModelConfig::Predictor::kMlp) {
    p.add("predictor.fc1.weight", in, c.predictor_hidden);
    p.add("predictor.fc1.bias", 1, c.predictor_hidden);
    p.add("predictor.fc2.weight", c.predictor_hidden, 1);
    p.add("predictor.fc2.bias", 1, 1);
  }
  if (c.has_support_head()) {
    p.add("support.fc1.weight", in, c.support_hidden);
    p.add("support.fc1.bias", 1, c.support_hidden);
    p.add("support.fc2.weight", c.support_hidden, 1);
    p.add("support.holder.weight", in, 1);
  }
  return p;
}

const TensorSpec* ParameterLayout::find(const std::string& name) const {
  for (const auto& t : tensors_)
    if (t.name == name) return &t;
  return nullptr;
}

const TensorSpec& ParameterLayout::at(const std::string& name) const {
  const TensorSpec* t = find(name);
  if (t == nullptr) throw Error("model parameters: no tensor named " + name);
  return *t;
}

}  // namespace gnnav::models
