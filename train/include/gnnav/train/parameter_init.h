#pragma once
// The one initialiser of both trainers: every tensor of a parameter buffer uniform in +-bound,
// the bound chosen per tensor by the model's rule (Glorot, torch.nn.Linear's 1/sqrt(fan_in), ...).
#include <functional>
#include <optional>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/models/parameters.h"

namespace gnnav::train {

// The bound of one tensor's values; nullopt leaves the tensor as it is and draws nothing.
using InitBound = std::function<std::optional<double>(const models::TensorSpec&)>;

// Fills the tensors in layout order, one draw of `rng` per value in storage order, so the same
// seed gives the same weights.
void initialise_uniform(const models::ParameterLayout& layout, std::vector<float>& values, Rng& rng,
                        const InitBound& bound);

// Glorot (Xavier) uniform: sqrt(6 / (fan_in + fan_out)).
double glorot_bound(const models::TensorSpec& spec);

}  // namespace gnnav::train
