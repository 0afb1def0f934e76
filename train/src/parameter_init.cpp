#include "gnnav/train/parameter_init.h"

#include <cmath>

namespace gnnav::train {

void initialise_uniform(const models::ParameterLayout& layout, std::vector<float>& values, Rng& rng,
                        const InitBound& bound) {
  for (const auto& spec : layout.tensors()) {
    const std::optional<double> b = bound(spec);
    if (!b) continue;
    float* t = values.data() + spec.offset;
    for (size_t i = 0; i < spec.size(); ++i) t[i] = static_cast<float>((2 * rng.uniform_double() - 1) * *b);
  }
}

double glorot_bound(const models::TensorSpec& spec) { return std::sqrt(6.0 / (spec.rows + spec.cols)); }

}  // namespace gnnav::train
