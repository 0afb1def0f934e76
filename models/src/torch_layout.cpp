#include "gnnav/models/torch_layout.h"

namespace gnnav::models {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// [rows, cols] row-major -> its transpose [cols, rows], row-major.
std::vector<float> transposed(const ConstMatrixMap<float>& m) {
  std::vector<float> out(static_cast<size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out[static_cast<size_t>(c * m.rows() + r)] = m(r, c);
  return out;
}

TorchTensor convert(const TensorSpec& s, const ConstMatrixMap<float>& m) {
  TorchTensor t{s.name, {}, std::vector<float>(m.data(), m.data() + m.size())};
  if (s.name == "embedding") {  // nn.Embedding: [num_embeddings, dim], as stored
    t.name = "embedding.weight";
    t.shape = {s.rows, s.cols};
  } else if (ends_with(s.name, ".att_src") || ends_with(s.name, ".att_dst")) {
    t.shape = {1, s.rows, s.cols};
  } else if (ends_with(s.name, ".bias")) {  // [1, n] -> [n]
    t.shape = {s.cols};
  } else {  // a Linear's weight, [in, out] -> [out, in]
    t.shape = {s.cols, s.rows};
    t.values = transposed(m);
  }
  return t;
}

}  // namespace

std::vector<TorchTensor> torch_state_dict(const ModelParameters& params) {
  std::vector<TorchTensor> out;
  for (const TensorSpec& s : params.layout.tensors()) out.push_back(convert(s, params.tensor(s.name)));
  return out;
}

}  // namespace gnnav::models
