// Delivering a step's firings and faults to the host's listeners, after the step (events.hpp).
#include "kbc/control/events.hpp"

#include <algorithm>

namespace kbc {

ControllerEvents::ControllerEvents(Controller& controller) : controller_(controller) {
  controller_.engine().set_tracing(true);
}

void ControllerEvents::add(ControllerListener& listener) { listeners_.push_back(&listener); }

void ControllerEvents::remove(ControllerListener& listener) {
  listeners_.erase(std::remove(listeners_.begin(), listeners_.end(), &listener), listeners_.end());
}

void ControllerEvents::deliver(long k, StepStatus status) const {
  const Trace& trace = controller_.engine().trace();
  for (ControllerListener* listener : listeners_) {
    if (trace.enabled())
      for (const Firing& firing : trace.firings()) listener->rule_fired(controller_, k, firing);
    for (int axis = 0; axis < controller_.axes(); ++axis) {
      const Fault fault = controller_.report(axis).fault;
      if (fault != Fault::none) listener->fault(controller_, k, axis, fault);
    }
    listener->step_done(controller_, k, status);
  }
}

int ControllerEvents::dropped() const { return controller_.engine().trace().dropped(); }

}  // namespace kbc
