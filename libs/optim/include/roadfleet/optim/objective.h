#pragma once
// Objective function types shared by the optimisers of roadfleet::optim. The library is
// generic: it knows nothing of vehicles or roads (the fleet objective is built on top).
#include <Eigen/Core>
#include <functional>

namespace roadfleet {

/// Cost of one trial point x (dim). Lower is better. NaN is treated as +infinity.
using TrialObjective = std::function<double(const Eigen::VectorXd& x)>;

/// Costs of a whole population at once: `trials` is dim x n, one trial per column;
/// `cost_out` arrives sized n and must be filled (not resized). The caller may
/// vectorise or thread across columns. NaN is treated as +infinity.
using BatchObjective = std::function<void(const Eigen::MatrixXd& trials, Eigen::VectorXd& cost_out)>;

}  // namespace roadfleet
