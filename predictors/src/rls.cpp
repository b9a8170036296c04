// Recursive least squares (see rls.hpp).
#include "kbc/predictors/rls.hpp"

#include <cmath>
#include <stdexcept>

namespace kbc {

std::vector<OptionProblem> Rls::problems(int parameters, const RlsOptions& options) {
  std::vector<OptionProblem> out;
  if (parameters < 1 || parameters > max_rls_parameters)
    out.push_back({"parameters", std::to_string(parameters) + " model parameters; between 1 and " +
                                     std::to_string(max_rls_parameters) + " are allowed"});
  if (!(options.forgetting > 0 && options.forgetting <= 1)) out.push_back({"forgetting", "must be in (0, 1]"});
  if (!(options.initial_covariance > 0 && options.initial_covariance <= max_initial_covariance))
    out.push_back({"initial_covariance", "must be greater than 0 and at most 1e12"});
  if (!(options.covariance_limit >= 0 && options.covariance_limit <= max_covariance_limit))
    out.push_back({"covariance_limit", "must be 0 (the initial trace) or greater, and at most 1e15"});
  return out;
}

std::string describe_problems(const std::string& what, const std::vector<OptionProblem>& problems) {
  std::string text = what + ":";
  for (std::size_t i = 0; i < problems.size(); ++i)
    text += (i ? "; " : " ") + problems[i].key + " " + problems[i].message;
  return text;
}

namespace {
const RlsOptions& checked(int parameters, const RlsOptions& options) {
  const auto found = Rls::problems(parameters, options);
  if (!found.empty()) throw std::invalid_argument(describe_problems("invalid RLS options", found));
  return options;
}
}  // namespace

Rls::Rls(int parameters, const RlsOptions& options)
    : options_(checked(parameters, options)),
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

void Rls::start_from(const RlsVector& theta, double covariance) {
  theta_ = theta;
  covariance_ = RlsMatrix::Identity(theta_.size(), theta_.size()) * covariance;
}

void Rls::reset_covariance() {
  covariance_ = RlsMatrix::Identity(theta_.size(), theta_.size()) * options_.initial_covariance;
  ++resets_;
}

}  // namespace kbc
