#pragma once
// Adam (Kingma & Ba) over the model's contiguous parameter buffer, as torch.optim.Adam does it:
// weight decay is L2 added to the gradient (coupled), bias-corrected moments.
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace gnnav::train {

struct AdamOptions {
  double lr = 0.005;
  double beta1 = 0.9, beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;
};

class Adam {
 public:
  Adam(size_t n, AdamOptions o) : o_(o), m_(n, 0.0f), v_(n, 0.0f) {}
  // params -= lr * m_hat / (sqrt(v_hat) + eps), elementwise, one step.
  void step(std::vector<float>& params, const std::vector<float>& grads) {
    ++t_;
    const double c1 = 1.0 - std::pow(o_.beta1, static_cast<double>(t_)),
                 c2 = 1.0 - std::pow(o_.beta2, static_cast<double>(t_));
    const float b1 = static_cast<float>(o_.beta1), b2 = static_cast<float>(o_.beta2);
    const float step = static_cast<float>(o_.lr / c1), eps = static_cast<float>(o_.eps);
    const float inv_sqrt_c2 = static_cast<float>(1.0 / std::sqrt(c2)), wd = static_cast<float>(o_.weight_decay);
    for (size_t i = 0; i < params.size(); ++i) {
      const float g = grads[i] + wd * params[i];
      m_[i] = b1 * m_[i] + (1 - b1) * g;
      v_[i] = b2 * v_[i] + (1 - b2) * g * g;
      params[i] -= step * m_[i] / (std::sqrt(v_[i]) * inv_sqrt_c2 + eps);
    }
  }
  long steps() const { return t_; }
  // The moments and the step count, for checkpoints.
  const std::vector<float>& first_moment() const { return m_; }
  const std::vector<float>& second_moment() const { return v_; }
  void restore(std::vector<float> m, std::vector<float> v, long t) {
    if (m.size() != m_.size() || v.size() != v_.size()) throw std::invalid_argument("Adam::restore: wrong sizes");
    m_ = std::move(m), v_ = std::move(v), t_ = t;
  }

 private:
  AdamOptions o_;
  std::vector<float> m_, v_;
  long t_ = 0;
};

}  // namespace gnnav::train
