// The prior model the servo was designed with (`predictor.prior: nominal`): the closed loop from reference
// to output that the subsystem's description of its servo implies (Subsystem::nominal_loop(): ArxServo and
// TwoLinkArmServo say how they get theirs), in the self-tuning predictor's θ layout (self_tuning.hpp: α for
// X(k−1) .. X(k−na), β for Xr(k−delay) .. Xr(k−delay−nb+1), with coupling the other axes' β, 0 here, with
// offset the constant; the same coefficients for the incremental model, whose increments obey the same
// equation). What the servo assumes, not the true plant: identification corrects the difference. The loop
// must fit the predictor's model exactly: its orders may exceed the loop's (the extra terms are 0), but a
// term the model has no place for is an error, as is a subsystem that does not know its nominal loop.
#pragma once

#include <string>
#include <vector>

#include "kbc/control/subsystem.hpp"
#include "kbc/predictors/self_tuning.hpp"

namespace kbc::sim {

// One θ per axis, or (theta empty) why there is none: the loop does not fit the model, or (known false) kbc
// does not know the nominal loop of this plant and servo.
struct NominalPrior {
  std::vector<std::vector<double>> theta;
  std::string error;
  bool known = true;
};

// The loop's θ for a self-tuning predictor with these options on `axes` axes (coupling terms 0), or why the
// loop does not fit its model.
NominalPrior prior_of(const NominalLoop& loop, int axes, const SelfTuningOptions& options);

// The subsystem's nominal loop on each axis, as prior_of puts it; an error (known false) for a subsystem that
// does not know it.
NominalPrior nominal_prior(const Subsystem& subsystem, const SelfTuningOptions& options);

}  // namespace kbc::sim
