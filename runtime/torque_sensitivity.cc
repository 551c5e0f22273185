#include <bipedgen/runtime/torque_sensitivity.h>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {

int TorqueSensitivity::Add(const State& state, model::Side support, bool double_support, const State* direction) {
  Query& q = queries_.emplace_back();
  q.state = state;
  if (direction != nullptr)
    q.direction = *direction;
  else
    q.direction.fill(0.0);
  q.support = model::SideIndex(support);
  q.double_support = double_support ? 1.0 : 0.0;
  return static_cast<int>(queries_.size()) - 1;
}

void TorqueSensitivity::Evaluate() {
  using Out = kernels::TorqueSensitivityOut;
  static_assert(Out::kCount == 2 * kJointCount);
  result_.resize(queries_.size());
  const std::size_t np = biped_->params.size();
  for (int g = 0; g < 2; ++g) {
    group_.clear();
    for (std::size_t i = 0; i < queries_.size(); ++i)
      if (queries_[i].support == g) group_.push_back(static_cast<int>(i));
    const std::size_t n = group_.size();
    if (n == 0) continue;
    // Element e of query s at [e * n + s], argument after argument.
    in_.resize((2 * kStateSize + np + 1) * n);
    double *state = in_.data(), *params = state + kStateSize * n, *both = params + np * n,
           *direction = both + n;
    for (std::size_t s = 0; s < n; ++s) {
      const Query& q = queries_[group_[s]];
      for (int e = 0; e < kStateSize; ++e) state[e * n + s] = q.state[e], direction[e * n + s] = q.direction[e];
      for (std::size_t e = 0; e < np; ++e) params[e * n + s] = biped_->params[e];
      both[s] = q.double_support;
    }
    out_.resize(Out::kCount * n);
    biped_->torque_sensitivity_batch[g](static_cast<int>(n), state, state + kJointCount * n,
                                        state + 2 * kJointCount * n, params, both, direction, out_.data());
    for (std::size_t s = 0; s < n; ++s)
      for (int e = 0; e < Out::kCount; ++e) result_[group_[s]][e] = out_[e * n + s];
  }
}

}  // namespace bipedgen::runtime
