// The joint torques of planned states under the force distribution Balance
// gives (eq. 10-11 at the ZMP in single support, eq. 16-20b in double
// support), with their derivatives along directions of the state, from the
// TorqueSensitivity kernels: what the optimizer's torque rows need. Queries
// are queued, then evaluated together, one batch call per standing leg.
#pragma once

#include <array>
#include <vector>

#include <bipedgen/runtime/biped_model.h>
#include <bipedgen/runtime/motion.h>

namespace bipedgen::runtime {

class TorqueSensitivity {
 public:
  static constexpr int kStateSize = 3 * kJointCount;  // q, qd, qdd
  using State = std::array<double, kStateSize>;

  // The model must outlive this.
  explicit TorqueSensitivity(const BipedModel& biped) : biped_(&biped) {}

  void Clear() noexcept { queries_.clear(); }
  // Queues the torques at state and their derivative along direction (zero
  // when null); its index for Torque and Derivative.
  int Add(const State& state, model::Side support, bool double_support, const State* direction);
  // Evaluates every queued query. The buffers grow to the largest batch and are kept.
  void Evaluate();

  // In q order [N m], and per unit of the direction.
  double Torque(int query, int joint) const noexcept { return result_[query][joint]; }
  double Derivative(int query, int joint) const noexcept { return result_[query][kJointCount + joint]; }

 private:
  struct Query {
    State state, direction;
    int support = 0;
    double double_support = 0.0;
  };
  const BipedModel* biped_;
  std::vector<Query> queries_;
  std::vector<int> group_;       // the queries of one standing leg
  std::vector<double> in_, out_;  // the batch call's arguments and outputs
  std::vector<std::array<double, 2 * kJointCount>> result_;
};

}  // namespace bipedgen::runtime
