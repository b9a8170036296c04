// Section VI's linear plant under the stable P servo, for the tests of the plant and of the predictors
// that identify it (the paper's Kp = 20.9 is kp = -20.9: the plant's gain is negative), and a way to drive it.
#pragma once

#include <random>

#include "kbc/control/predictor.hpp"
#include "kbc/plants/arx_servo.hpp"

inline kbc::ArxServoModel paper_loop() {
  kbc::ArxServoModel m;
  m.a = {0.45181, 0.47546};
  m.b = {-0.04560, -0.00404};
  m.kp = -20.9;
  return m;
}

// Drives the paper loop from `plant` for `samples` samples under references drawn uniformly from
// [-5, 5] (seeded, so the run repeats; random, so the model is identifiable), the predictor observing
// the output plus `offset`. After each sample's reference is chosen and begin_sample has run,
// visit(k, reference) is called, before the loop steps.
template <class Visit>
void drive_paper_loop(const kbc::ArxServo& loop, kbc::SubsystemState& plant, const kbc::Predictor& predictor,
                      kbc::PredictorState& state, unsigned seed, int samples, double offset, Visit visit) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> draw(-5, 5);
  double applied = 0;
  bool first = true;
  for (int k = 0; k < samples; ++k) {
    double y = 0;
    loop.output(plant, &y);
    y += offset;
    predictor.observe(state, &y, first ? &y : &applied);
    first = false;
    applied = draw(rng);
    predictor.begin_sample(state, &applied);
    visit(k, applied);
    loop.step(plant, &applied);
  }
}

// The loop's output `steps` samples after `plant` with the reference held at `reference`, on a copy.
inline double output_ahead(const kbc::ArxServo& loop, const kbc::SubsystemState& plant, double reference,
                           int steps = 1) {
  auto copy = plant.clone();
  for (int i = 0; i < steps; ++i) loop.step(*copy, &reference);
  double y = 0;
  loop.output(*copy, &y);
  return y;
}
