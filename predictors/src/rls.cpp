// Recursive least squares (see rls.hpp).
#include "kbc/predictors/rls.hpp"

#include <cmath>

namespace kbc {

Rls::Rls(int parameters, const RlsOptions& options)
    : options_(options),
      theta_(RlsVector::Zero(parameters)),
      covariance_(RlsMatrix::Identity(parameters, parameters) * options.initial_covariance) {
  if (!(options_.covariance_limit > 0)) options_.covariance_limit = options_.initial_covariance * parameters;
}

double Rls::update(const RlsVector& regressor, double measurement) {
  const double error = measurement - regressor.dot(theta_);
  const RlsVector p_phi = covariance_ * regressor;
  const double denominator = options_.forgetting + regressor.dot(p_phi);
  if (!(denominator > 0.0) || !std::isfinite(error)) return error;  // keep the estimate; never divide by 0
  const RlsVector gain = p_phi / denominator;
  const RlsVector previous = theta_;
  theta_ += gain * error;
  covariance_ -= gain * p_phi.transpose();
  covariance_ /= options_.forgetting;
  covariance_ = (0.5 * (covariance_ + covariance_.transpose())).eval();
  const double trace = covariance_.trace();
  if (trace > options_.covariance_limit) covariance_ *= options_.covariance_limit / trace;
  if (!theta_.allFinite() || !std::isfinite(trace)) {  // diverged: keep the last estimate, relearn fast
    theta_ = previous;
    covariance_ = RlsMatrix::Identity(theta_.size(), theta_.size()) * options_.initial_covariance;
    ++resets_;
  }
  return error;
}

void Rls::reset_covariance() {
  covariance_ = RlsMatrix::Identity(theta_.size(), theta_.size()) * options_.initial_covariance;
  ++resets_;
}

}  // namespace kbc
