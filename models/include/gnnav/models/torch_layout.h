#pragma once
// A model's parameters in PyTorch's layout, under PyTorch Geometric's names and shapes, for
// `gnnav model export --torch` (docs/models.md, "PyTorch"). gnnav stores a layer's weight
// [in, out] so that a layer is x * W; torch.nn.Linear stores W^T, [out, in]. GATConv keeps its
// attention vectors as [1, H, F] and its bias as a vector. So:
//   gat.L.lin.weight        [H*F, in]     (transposed)     gat.L.att_src/att_dst  [1, H, F]
//   gat.L.bias              [H*F] or [F]
//   predictor.fc1.weight    [hidden, out] (transposed)     predictor.fc1.bias     [hidden]
//   predictor.fc2.weight    [1, hidden]                    predictor.fc2.bias     [1]
//   support.fc1.weight      [support, out] (transposed)    support.fc1.bias       [support]
//   support.fc2.weight      [1, support]                   support.holder.weight  [1, out]
//   embedding.weight        [num_nodes, learned_dim]       (torch.nn.Embedding)
// A module with those parameters loads the result with load_state_dict(strict=True).
#include <cstdint>
#include <string>
#include <vector>

#include "gnnav/models/parameters.h"

namespace gnnav::models {

struct TorchTensor {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<float> values;  // row-major in `shape`
};

// Every parameter of `params`, in the layout order, converted as above.
std::vector<TorchTensor> torch_state_dict(const ModelParameters& params);

}  // namespace gnnav::models
