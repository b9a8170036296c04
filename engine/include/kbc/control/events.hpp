// Listeners for what a controller's step did, like a rule engine's agenda listeners: a rule fired (in
// firing order, with the facts it fired on), an axis fell back because of a fault, the step's status.
// They are delivered after the step, from the engine's trace and the axes' reports, by the host's own
// call, never from inside Controller::step(): the step stays real-time whatever a listener does.
//
//   kbc::ControllerEvents events(*controller);   // turns the engine's tracing on (allocates, once)
//   events.add(my_listener);                      // a ControllerListener the host owns
//   every sample: status = controller->step(input, xr); events.deliver(input.k, status);
//
// deliver() does bounded work (the step's firings, at most EngineOptions::trace_capacity, plus one call
// per faulted axis) and allocates nothing; a listener that must be real-time must not allocate either.
// Firings beyond the trace's capacity are not delivered: dropped() says how many of the last step.
#pragma once

#include <vector>

#include "kbc/control/controller.hpp"

namespace kbc {

class ControllerListener {
 public:
  virtual ~ControllerListener() = default;
  // A rule fired during sample k: `firing.rule` indexes controller.engine().rules().rules.
  virtual void rule_fired(const Controller& /*controller*/, long /*k*/, const Firing& /*firing*/) {}
  // An axis fell back (or used the best augment so far) for `fault` during sample k.
  virtual void fault(const Controller& /*controller*/, long /*k*/, int /*axis*/, Fault /*fault*/) {}
  // After the firings and faults of sample k.
  virtual void step_done(const Controller& /*controller*/, long /*k*/, StepStatus /*status*/) {}
};

class ControllerEvents {
 public:
  // Turns tracing on in the controller's engine; the controller must outlive this object. (Controller::
  // reload() keeps tracing on.)
  explicit ControllerEvents(Controller& controller);
  // Between steps; the listener must outlive its registration. Listeners are called in the order added.
  void add(ControllerListener& listener);
  void remove(ControllerListener& listener);
  std::size_t listeners() const { return listeners_.size(); }
  // After controller.step() for sample k returned `status`: every listener gets the step's firings in
  // order, then each faulted axis, then step_done. Bounded, no allocation.
  void deliver(long k, StepStatus status) const;
  int dropped() const;  // firings of the last step beyond the trace's capacity, not delivered

 private:
  Controller& controller_;
  std::vector<ControllerListener*> listeners_;
};

}  // namespace kbc
