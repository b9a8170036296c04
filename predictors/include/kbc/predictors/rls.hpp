// Recursive least squares with exponential forgetting, in fixed-capacity Eigen storage (at most
// max_rls_parameters parameters, sizes chosen at run time, never on the heap):
//   ε = y − φᵀθ,  L = Pφ / (λ + φᵀPφ),  θ ← θ + Lε,  P ← (P − LφᵀP) / λ.
// Guarded against windup: P is symmetrised after every update and, when its trace exceeds
// `covariance_limit`, scaled back to it (a trace bound, Goodwin & Sin). Guarded against divergence:
// an update that would leave θ or P non-finite is undone and P reset to p0 I (counted in resets()).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace kbc {

inline constexpr int max_rls_parameters = 8;
// Above these a covariance loses the data's digits: P φ products near 1e12 |φ|² and updates that subtract them.
inline constexpr double max_initial_covariance = 1e12;
inline constexpr double max_covariance_limit = 1e15;
using RlsVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_rls_parameters, 1>;
using RlsMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_rls_parameters, max_rls_parameters>;

struct RlsOptions {
  double forgetting = 1.0;          // λ in (0, 1]
  double initial_covariance = 1e4;  // P(0) = p0 I
  // Bound on trace(P); 0: the initial trace, p0 n. More than that is uncertainty the estimator never
  // had: under a forgetting factor below 1 and poor excitation (a constant reference), P would grow
  // without bound and the next excitation would throw θ about (estimator windup).
  double covariance_limit = 0;
};

// One option out of its range: the option's name and what it must be.
struct OptionProblem {
  std::string key;
  std::string message;
};
// "WHAT: key message; key message": the text of the exception a predictor's constructor throws.
std::string describe_problems(const std::string& what, const std::vector<OptionProblem>& problems);

class Rls {
 public:
  // Throws std::invalid_argument (with problems()' text) for options out of their ranges.
  Rls(int parameters, const RlsOptions& options);
  // What is wrong with these options: 1 ≤ parameters ≤ max_rls_parameters, λ in (0, 1], p0 > 0 and
  // finite, covariance_limit ≥ 0 and finite. Empty when they are fine.
  static std::vector<OptionProblem> problems(int parameters, const RlsOptions& options);
  // One update with regressor φ and measurement y; returns the a-priori error ε.
  double update(const RlsVector& regressor, double measurement);
  const RlsVector& theta() const { return theta_; }
  void set_theta(const RlsVector& theta) { theta_ = theta; }  // e.g. a test's hand-made model
  // A prior: θ and P = covariance I to start from (a reset still restores p0 I; not counted as one).
  void start_from(const RlsVector& theta, double covariance);
  const RlsMatrix& covariance() const { return covariance_; }
  int size() const { return static_cast<int>(theta_.size()); }
  long resets() const { return resets_; }
  void reset_covariance();  // P = p0 I: relearn quickly, keeping θ
  // What changes (θ, P, the resets), for a checkpoint (kbc/rules/state_io.hpp); the sizes must match.
  template <class Archive>
  void visit_state(Archive& a) {
    std::uint64_t n = static_cast<std::uint64_t>(theta_.size());
    a.field(n);
    if constexpr (Archive::reading) {
      a.expect(n, static_cast<std::size_t>(theta_.size()), "the RLS estimate");
      if (!a.ok()) return;
    }
    a.bytes(theta_.data(), static_cast<std::size_t>(theta_.size()) * sizeof(double));
    a.bytes(covariance_.data(), static_cast<std::size_t>(covariance_.size()) * sizeof(double));
    a.field(resets_);
  }

 private:
  RlsOptions options_;
  RlsVector theta_;
  RlsMatrix covariance_;
  long resets_ = 0;
};

}  // namespace kbc
