#pragma once
// All trainable parameters in one contiguous float buffer (llm.c style), with a named view per
// tensor. The layout is a pure function of the config, in this order:
//   embedding                [num_nodes, learned_dim]        (learned features only)
//   gat.L.lin.weight         [in_L, H_L * F_L]
//   gat.L.att_src, att_dst   [H_L, F_L]
//   gat.L.bias               [1, H_L * F_L] if concat else [1, F_L]
//   predictor.fc1.weight     [out, hidden]   predictor.fc1.bias [1, hidden]     (MLP only)
//   predictor.fc2.weight     [hidden, 1]     predictor.fc2.bias [1, 1]          (MLP only)
//   support.fc1.weight       [out, support]  support.fc1.bias [1, support]      (support head only)
//   support.fc2.weight       [support, 1]    support.holder.weight [out, 1]     (support head only)
// Weights are stored [in, out], so a layer is x * W (PyTorch stores W^T).
#include <cstddef>
#include <string>
#include <vector>

#include "gnnav/models/model_config.h"
#include "gnnav/models/tensor.h"

namespace gnnav::models {

struct TensorSpec {
  std::string name;
  int rows = 0, cols = 0;
  size_t offset = 0;  // in floats, into the buffer
  size_t size() const { return static_cast<size_t>(rows) * static_cast<size_t>(cols); }
};

class ParameterLayout {
 public:
  static ParameterLayout for_config(const ModelConfig& config);
  const std::vector<TensorSpec>& tensors() const { return tensors_; }
  const TensorSpec* find(const std::string& name) const;
  const TensorSpec& at(const std::string& name) const;  // throws gnnav::Error if absent
  size_t total() const { return total_; }
  // Appends a tensor after the others (other models build their layouts with it).
  void add(std::string name, int rows, int cols);

 private:
  std::vector<TensorSpec> tensors_;
  size_t total_ = 0;
};

// The parameters of one model: its config, the layout, and the values.
struct ModelParameters {
  ModelConfig config;
  ParameterLayout layout;
  std::vector<float> values;

  explicit ModelParameters(const ModelConfig& c)
      : config(c), layout(ParameterLayout::for_config(c)), values(layout.total(), 0.0f) {}
  MatrixMap<float> tensor(const std::string& name) {
    const TensorSpec& s = layout.at(name);
    return MatrixMap<float>(values.data() + s.offset, s.rows, s.cols);
  }
  ConstMatrixMap<float> tensor(const std::string& name) const {
    const TensorSpec& s = layout.at(name);
    return ConstMatrixMap<float>(values.data() + s.offset, s.rows, s.cols);
  }
};

}  // namespace gnnav::models
