// The nominal prior of a scenario's loop (see nominal_prior.hpp).
#include "kbc/sim/nominal_prior.hpp"

#include <algorithm>

namespace kbc::sim {

namespace {
NominalPrior failed(std::string why) { return NominalPrior{{}, std::move(why), true}; }

std::string lag(int samples) { return "X(k-" + std::to_string(samples) + ")"; }
std::string reference_lag(int samples) { return "Xr(k-" + std::to_string(samples) + ")"; }
}  // namespace

NominalPrior prior_of(const NominalLoop& loop, int axes, const SelfTuningOptions& o) {
  const int na = o.output_order, nb = o.input_order, d = o.delay;
  for (int i = na; i < static_cast<int>(loop.alpha.size()); ++i)
    if (loop.alpha[i] != 0.0)
      return failed("the nominal loop has a term in " + lag(i + 1) + ", beyond the predictor's output_order " +
                    std::to_string(na) + " (set output_order: " + std::to_string(loop.alpha.size()) + ")");
  for (int j = 0; j < static_cast<int>(loop.beta.size()); ++j) {
    if (loop.beta[j] == 0.0) continue;
    const int back = j + 1;  // beta[j] weighs Xr(k − back)
    if (back < d)
      return failed("the nominal loop answers the reference after " + std::to_string(back) + " sample(s) (a term in " +
                    reference_lag(back) + "), sooner than the predictor's delay " + std::to_string(d));
    if (back >= d + nb)
      return failed("the nominal loop has a term in " + reference_lag(back) + ", beyond the predictor's delay " +
                    std::to_string(d) + " and input_order " + std::to_string(nb) +
                    " (set input_order: " + std::to_string(back - d + 1) + ")");
  }
  const int size = self_tuning_parameters(axes, o);
  std::vector<double> theta(static_cast<std::size_t>(size), 0.0);  // coupling and offset terms stay 0
  for (int i = 0; i < na && i < static_cast<int>(loop.alpha.size()); ++i) theta[i] = loop.alpha[i];
  for (int j = 0; j < nb; ++j) {
    const int at = d - 1 + j;  // Xr(k − delay − j) is beta[delay − 1 + j]
    if (at < static_cast<int>(loop.beta.size())) theta[na + j] = loop.beta[at];
  }
  return NominalPrior{std::vector<std::vector<double>>(static_cast<std::size_t>(axes), theta), "", true};
}

NominalPrior nominal_prior(const Subsystem& subsystem, const SelfTuningOptions& options) {
  if (const auto loop = subsystem.nominal_loop()) return prior_of(*loop, subsystem.axes(), options);
  return NominalPrior{{},
                      "kbc knows it for plant arx with servo proportional and for plant two_link_arm with servo "
                      "computed_torque; give the prior's coefficients as a list",
                      false};
}

}  // namespace kbc::sim
