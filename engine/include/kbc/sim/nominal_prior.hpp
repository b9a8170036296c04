// The prior model the servo was designed with (`predictor.prior: nominal`): the closed loop from reference
// to output that the scenario's description of the servo implies, in the self-tuning predictor's θ layout
// (self_tuning.hpp: α for X(k−1) .. X(k−na), β for Xr(k−delay) .. Xr(k−delay−nb+1), with coupling the other
// axes' β, with offset the constant; the same coefficients for the incremental model, whose increments obey
// the same equation). What the servo assumes, not the true plant: identification corrects the difference.
//   arx + proportional: y(k) = Σ a_i y(k−i) + Σ b_j u(k−j) and u(k) = kp (r(k) − y(k)) give
//     y(k) = Σ_i (a_i − kp b_i) y(k−i) + Σ_j kp b_j r(k−j)
//   (the plant's coefficients at k = 0: its noise, sensor noise and later `changes` are not in it).
//   two_link_arm + computed_torque: with its model taken as the plant, the servo makes each joint
//   q̈ = v(k) = Kp (r(k) − q(k)) − Kd q̇(k), the acceleration held over each sample of T; exactly, over one sample,
//     q(k+1) = q(k) + T q̇(k) + T²/2 v(k),  q̇(k+1) = q̇(k) + T v(k),
//   whose transfer function from r to q is
//     q(k) = (2 − T Kd − T² Kp / 2) q(k−1) − (1 − T Kd + T² Kp / 2) q(k−2) + T² Kp / 2 (r(k−1) + r(k−2)),
//   the same for both joints, and no coupling between them (the coupling terms are 0).
// The closed loop must fit the predictor's model exactly: its orders may exceed the loop's (the extra terms
// are 0), but a term the model has no place for is an error, as is any other plant or servo.
#pragma once

#include <string>
#include <vector>

#include "kbc/control/subsystem.hpp"
#include "kbc/predictors/self_tuning.hpp"

namespace kbc::sim {

// A closed loop from reference to output, X(k) = Σ alpha[i] X(k−1−i) + Σ beta[j] Xr(k−1−j).
struct ClosedLoop {
  std::vector<double> alpha;
  std::vector<double> beta;
};

// One θ per axis, or (theta empty) why there is none: the loop does not fit the model, or (known false) kbc
// does not know the nominal loop of this plant and servo.
struct NominalPrior {
  std::vector<std::vector<double>> theta;
  std::string error;
  bool known = true;
};

// The loop's θ for a self-tuning predictor with these options on `axes` axes (coupling terms 0), or why the
// loop does not fit its model.
NominalPrior prior_of(const ClosedLoop& loop, int axes, const SelfTuningOptions& options);

// The nominal loop of each axis of the subsystem, as prior_of puts it; an error for a plant and servo whose
// nominal loop kbc does not know.
NominalPrior nominal_prior(const Subsystem& subsystem, const SelfTuningOptions& options);

}  // namespace kbc::sim
