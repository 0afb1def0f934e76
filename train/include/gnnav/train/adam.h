#pragma once
// Adam (Kingma & Ba) over the model's contiguous parameter buffer, as torch.optim.Adam does it:
// weight decay is L2 added to the gradient (coupled), bias-corrected moments. The state lives
// apart from the step, so a trainer keeps it with the rest of what a checkpoint saves.
#include <cmath>
#include <cstddef>
#include <vector>

namespace gnnav::train {

struct AdamOptions {
  double lr = 0.005;
  double beta1 = 0.9, beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;
};

// Adam's whole state: the moments, one per parameter, and the steps taken.
struct AdamState {
  explicit AdamState(size_t n = 0) : m(n, 0.0f), v(n, 0.0f) {}
  std::vector<float> m, v;
  long t = 0;
};

// params -= lr * m_hat / (sqrt(v_hat) + eps), elementwise, one step.
inline void adam_step(const AdamOptions& o, AdamState& s, std::vector<float>& params, const std::vector<float>& grads) {
  ++s.t;
  const double c1 = 1.0 - std::pow(o.beta1, static_cast<double>(s.t)),
               c2 = 1.0 - std::pow(o.beta2, static_cast<double>(s.t));
  const float b1 = static_cast<float>(o.beta1), b2 = static_cast<float>(o.beta2);
  const float step = static_cast<float>(o.lr / c1), eps = static_cast<float>(o.eps);
  const float inv_sqrt_c2 = static_cast<float>(1.0 / std::sqrt(c2)), wd = static_cast<float>(o.weight_decay);
  for (size_t i = 0; i < params.size(); ++i) {
    const float g = grads[i] + wd * params[i];
    s.m[i] = b1 * s.m[i] + (1 - b1) * g;
    s.v[i] = b2 * s.v[i] + (1 - b2) * g * g;
    params[i] -= step * s.m[i] / (std::sqrt(s.v[i]) * inv_sqrt_c2 + eps);
  }
}

}  // namespace gnnav::train
