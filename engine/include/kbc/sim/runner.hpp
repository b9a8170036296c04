// Runs a scenario: the baseline loop (Xr = Xd) and the controlled loop side by side on the same
// subsystem and trajectory, and collects what the summary and the trace report.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "kbc/sim/faults.hpp"
#include "kbc/sim/scenario.hpp"
#include "kbc/sim/series_memory.hpp"

namespace kbc::sim {

struct AxisSeries {
  std::string name;
  Series<double> desired, reference, output, baseline_output, augment, predicted_error, predicted_output;
  Series<double> measured;  // X(k) as the controller read it: the servo's measurement, after injected faults
  Series<double> gain;      // the self-tuning model's dX̂(k+d)/dXr(k) at sample k (NaN for other predictors)
  Series<int> iterations;
  Series<char> passed_through;
  Series<int> supervision;        // the supervision rules' state per sample (0: engaged)
  Series<double> servo_alone;     // the predictor's estimate of X(k) under the servo alone
  Series<double> reading_offset;  // the offset the predictor took out of the reading (its bias gate's)
  Series<char> trusted;           // the predictor's ready() after the step
  Series<Fault> faults;           // per sample, when any fault occurred (else empty)
  double ms_baseline = 0, ms_kbc = 0;
  long warmup_samples = 0;         // samples before the predictor was first trusted on this axis
  double ms_kbc_after_warmup = 0;  // MS over the samples whose output the searched references decided
  double max_abs_augment_change = 0;
  long augmented_samples =
      0;  // samples whose reference kbc moved (augment c != 0); 0: the servo alone's reference throughout
  // The paper's eq. (10): with e_p = X − X̂ᶠ the iteratively computed prediction error and e_t = X − Xd,
  // |e_p| − ε ≤ |e_t| ≤ |e_p| + ε. It follows from |X̂ᶠ − Xd| ≤ ε, so it must hold on every search that
  // ended within ε; searches that stopped otherwise (timeout, bound) may break it.
  struct ErrorBound {
    long samples = 0;          // searched samples checked
    long converged = 0;        // of which |X̂ᶠ − Xd| ≤ ε
    double held_fraction = 0;  // of all checked samples
    double held_fraction_converged = 0;
    double worst_violation = 0;  // largest amount by which a sample broke the bound (0: none)
    double rms_prediction_error = 0, rms_tracking_error = 0;
  } error_bound;
};

// How an injected fault went: when the tracking error came back to its level before the fault
// (recovery.hpp), when the axis was searched again, and MS from its start until it recovered (to the end
// of the run if it never did), for the controlled run and the servo alone over the same samples.
struct FaultOutcome {
  FaultSpec spec;
  int axis = 0;
  long recovered_at = -1;         // first sample of recovery_window with |X − Xd| in the band (-1: never)
  long samples_to_recover = -1;   // recovered_at − the fault's end (-1: never)
  double recovery_threshold = 0;  // the band: max(2 × RMS |X − Xd| before the fault, the floor)
  long search_resumed_at = -1;    // first sample searched again at or after the fault's end (-1: never)
  long samples_to_resume = -1;    // from the fault's end
  double ms_kbc = 0, ms_baseline = 0;
};

struct RunReport {
  std::string scenario;
  std::string predictor;
  long steps = 0;
  std::vector<AxisSeries> axes;
  double iterations_mean = 0;
  int iterations_max = 0;
  double firings_mean = 0;
  int firings_max = 0;
  std::map<std::string, std::uint64_t> rules_fired;
  std::map<std::string, std::uint64_t> counters;  // from rules' `counter:` (timeouts, bound_hits, ...)
  long passthrough_samples = 0;                   // axis-samples passed through (predictor not trusted, or a fault)
  long firing_cap_samples = 0;
  long fault_samples = 0;
  long operator_requests = 0;                // the rules asked the operator for a new bound
  std::map<std::string, long> fault_counts;  // axis-samples per kind of fault (controller-detected)
  std::vector<FaultOutcome> fault_outcomes;
  // The controlled run's plant gave an output that is not finite (or beyond max_signal_magnitude) at `sample`
  // on `axes`; the run stopped there, its MS are over the samples before (-1: it never did). kbc run exits 1.
  struct PlantFault {
    long sample = -1;
    std::vector<int> axes;
  } plant_fault;
  double predictions_mean = 0;  // predictor evaluations per sample
  Series<int> firings;          // per sample
};

struct RunSnapshot;  // checkpoint.hpp

struct RunOptions {
  // Called around the controller's step of every sample (e.g. to trace one sample and explain it).
  std::function<void(long k, Controller&controller)> before_step, after_step;
  // Called just before the controller's step of every sample, after before_step, with what it is given (the
  // measurement after the injected faults): e.g. to step a clone of the controller on the same input.
  std::function<void(const SampleInput& input, Controller& controller)> about_to_step;
  std::function<void(Controller& controller)> after_run;
  long stop_after = -1;  // end the controlled run after this sample (-1: run them all)
  // Checkpoints (checkpoint.hpp): `checkpoint` is called between two samples of the controlled run, after
  // each, with all the run changes (false ends the run there); `resume` sets them, before the controlled run,
  // as a checkpoint saved them (false: the run is refused, with diagnostics).
  std::function<bool(const RunSnapshot& snapshot)> checkpoint;
  std::function<bool(RunSnapshot& snapshot, Diagnostics& diagnostics)> resume;
};

// Builds the controller and runs; nullopt with diagnostics if the controller cannot be built.
std::optional<RunReport> run_scenario(const Scenario& scenario, const RunOptions& options, Diagnostics& diagnostics);

// Fills each axis's error_bound from its series (eps: the tolerance the searches stopped at).
void check_error_bound(RunReport& report, int horizon, double eps);

// MS over k = first..T of (X(k) − Xd(k))²; first = 1 is the summary's MS. end >= 0: over k < end only.
double mean_square_error(const Series<double>& output, const Series<double>& desired, std::size_t first = 1,
                         long end = -1);

}  // namespace kbc::sim
