// kbc.Controller's copy and checkpoint: clone() (Controller::clone with the host functions bound to the copy's
// handle), save_state() and load_state() (Controller::save_state/load_state inside a short checked header).
//
// The bytes: a text header of five lines, then the payload.
//   kbc controller state 1             the format's version
//   rules 0123456789abcdef             the fingerprint of the rule base the controller runs
//   predictor self_tuning              the predictor's name
//   axes 2
//   payload 12345 0123456789abcdef     the payload's size and its FNV-1a hash
// The payload: the controller's state (engine, predictor, reports) and the last step's outcome as the handle
// keeps it (status, k, references, Xd(k), Xd(k+d)). A state is read into a copy of the controller, which
// replaces it only once all of it was read: on any error the controller is left as it was.
#include <cinttypes>
#include <cstdio>

#include "controller_handle.hpp"
#include "kbc/control/events.hpp"
#include "kbc/rules/compiled.hpp"
#include "kbc/rules/state_io.hpp"

namespace kbc::python {

namespace {

constexpr int state_format_version = 5;
constexpr const char* state_magic = "kbc controller state ";

std::string hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, value);
  return text;
}

// What the handle keeps of the last step, besides the C++ controller.
struct LastStep {
  StepStatus status = StepStatus::ok;
  long k = -1;
  std::vector<double> references, desired, target;
};

template <class Archive>
void visit_last_step(Archive& a, LastStep& last, std::size_t axes) {
  int status = static_cast<int>(last.status);
  a.field(status);
  a.field(last.k);
  a.field(last.references);
  a.field(last.desired);
  a.field(last.target);
  if constexpr (Archive::reading) {
    if (!a.ok()) return;
    if (status < static_cast<int>(StepStatus::ok) || status > static_cast<int>(StepStatus::fault))
      return a.fail("a step status out of range");
    last.status = static_cast<StepStatus>(status);
    a.expect(last.references.size(), axes, "the references");
    if (last.desired.size() != 0) a.expect(last.desired.size(), axes, "the last step's Xd(k)");
    if (last.target.size() != 0) a.expect(last.target.size(), axes, "the last step's Xd(k+d)");
  }
}

std::uint64_t fingerprint_of(const ControllerHandle& h) {
  return rule_base_fingerprint(h.controller->engine().rules());
}

[[noreturn]] void refuse(const std::string& why) {
  throw LoadError("load_state: error: " + why + " (the controller is unchanged)");
}

// The header's lines, checked against `h`; the payload.
std::string payload_of(const ControllerHandle& h, const std::string& bytes) {
  std::size_t at = 0;
  auto line = [&](const char* key) {
    const std::size_t end = bytes.find('\n', at);
    const std::string prefix = std::string(key) + " ";
    if (end == std::string::npos || end - at > 200 || bytes.compare(at, prefix.size(), prefix) != 0) {
      if (at == 0) refuse("not a kbc controller state (the bytes Controller.save_state() returns)");
      refuse("a broken controller state: expected its line '" + prefix + "...'");
    }
    std::string value = bytes.substr(at + prefix.size(), end - at - prefix.size());
    at = end + 1;
    return value;
  };
  const std::string version = line("kbc controller state");
  if (version != std::to_string(state_format_version))
    refuse("controller state format version '" + version + "'; this kbc reads version " +
           std::to_string(state_format_version));
  const std::string rules = line("rules");
  if (rules != hex(fingerprint_of(h)))
    refuse("the state is of another rule base (fingerprint " + rules + "; this controller's, " +
           h.controller->engine().rules().source_file + ", is " + hex(fingerprint_of(h)) + ")");
  const std::string predictor = line("predictor");
  if (predictor != h.predictor->name())
    refuse("the state is of the predictor '" + predictor + "'; this controller's is '" + h.predictor->name() + "'");
  const std::string axes = line("axes");
  if (axes != std::to_string(h.controller->axes()))
    refuse("the state is of " + axes + " axes; this controller has " + std::to_string(h.controller->axes()));
  const std::string payload = line("payload");
  unsigned long long size = 0;
  std::uint64_t hash = 0;
  char rest = 0;
  if (std::sscanf(payload.c_str(), "%llu %16" SCNx64 "%c", &size, &hash, &rest) != 2)
    refuse("a broken controller state: expected its line 'payload SIZE HASH'");
  const std::size_t left = bytes.size() - at;
  if (left < size)
    refuse("the state is truncated: " + std::to_string(left) + " bytes of payload, " + std::to_string(size) +
           " expected");
  if (left > size) refuse("the state has " + std::to_string(left - size) + " bytes after its payload");
  std::string data = bytes.substr(at);
  if (fnv1a(data) != hash)
    refuse("the state is corrupt: its payload's hash is " + hex(fnv1a(data)) + ", its header says " + hex(hash));
  return data;
}

}  // namespace

std::unique_ptr<ControllerHandle> clone_controller(const ControllerHandle& h) {
  auto copy = std::make_unique<ControllerHandle>();
  copy->rules = h.rules;
  copy->predictor = h.predictor;
  copy->functions = h.functions;
  copy->initial = h.initial;
  copy->controller = h.controller->clone(copy->host_functions());
  if (!copy->controller)
    throw py::value_error("clone: the predictor '" + h.predictor->name() + "' cannot copy its state");
  copy->tracked = h.tracked;  // an oracle's copy reads the same plant state until track() gives it its own
  copy->references = h.references;
  copy->last_desired = h.last_desired;
  copy->last_target = h.last_target;
  copy->last_k = h.last_k;
  copy->status = h.status;
  copy->warnings = h.warnings;
  return copy;  // no listeners; the counters (steps, host_calls, host_errors, ...) start at 0
}

py::bytes save_controller_state(const ControllerHandle& h) {
  StateWriter out;
  h.controller->save_state(out);
  LastStep last{h.status, h.last_k, h.references, h.last_desired, h.last_target};
  visit_last_step(out, last, h.references.size());
  if (!out.ok()) throw py::value_error("save_state: error: " + out.error());
  const std::string& payload = out.data();
  const std::string header = state_magic + std::to_string(state_format_version) + "\nrules " + hex(fingerprint_of(h)) +
                             "\npredictor " + h.predictor->name() + "\naxes " + std::to_string(h.controller->axes()) +
                             "\npayload " + std::to_string(payload.size()) + " " + hex(fnv1a(payload)) + "\n";
  return py::bytes(header + payload);
}

void load_controller_state(ControllerHandle& h, const std::string& bytes) {
  if (h.controller->stepping()) refuse("called during a step (from a host function): load between two steps");
  const std::string payload = payload_of(h, bytes);
  auto fresh = h.controller->clone(h.host_functions());  // the same configuration; its state is replaced
  if (!fresh) refuse("the predictor '" + h.predictor->name() + "' cannot load a state");
  // The listeners move to the copy before its state is read: ControllerEvents turns tracing on, which empties
  // the trace (the last step's firings, that the state brings).
  std::unique_ptr<ControllerEvents> events;
  if (h.events) {
    events = std::make_unique<ControllerEvents>(*fresh);
    for (auto& listener : h.listeners) events->add(*listener);
  }
  StateReader in(payload.data(), payload.size());
  fresh->load_state(in);
  LastStep last;
  if (in.ok()) visit_last_step(in, last, h.references.size());
  if (in.ok() && !in.at_end()) in.fail("data left after the controller's state");
  if (!in.ok()) refuse("the state does not fit this controller: " + in.error());
  // Tracing is the handle's configuration (trace=True, listeners), not the state's.
  const bool tracing = h.controller->engine().trace().enabled();
  if (fresh->engine().trace().enabled() != tracing) fresh->engine().set_tracing(tracing);
  h.events = std::move(events);  // before the controller it refers to goes
  h.controller = std::move(fresh);
  h.status = last.status;
  h.last_k = last.k;
  h.references = std::move(last.references);
  h.last_desired = std::move(last.desired);
  h.last_target = std::move(last.target);
}

}  // namespace kbc::python
