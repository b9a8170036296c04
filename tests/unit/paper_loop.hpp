// Section VI's linear plant under the stable P servo, for the tests of the plant and of the predictors
// that identify it (DESIGN.md: the paper's Kp = 20.9 is kp = -20.9).
#pragma once

#include "kbc/plants/arx_servo.hpp"

inline kbc::ArxServoModel paper_loop() {
  kbc::ArxServoModel m;
  m.a = {0.45181, 0.47546};
  m.b = {-0.04560, -0.00404};
  m.kp = -20.9;
  return m;
}
