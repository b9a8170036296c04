// The scenario layer from Python: kbc.run (the CLI's `kbc run`), the sweep's points (`kbc sweep`), and
// learned knowledge and explanations for a Python-stepped controller. The only binding file that
// includes the scenario layer's headers (tools/kbc/): what moves with it is here.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "bindings.hpp"
#include "controller_handle.hpp"
#include "kbc/sim/atomic_write.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/explain.hpp"
#include "kbc/sim/learned.hpp"
#include "kbc/sim/report.hpp"
#include "kbc/sim/run_checks.hpp"
#include "kbc/sim/runner.hpp"
#ifdef KBC_HAVE_MUJOCO
#include "mujoco_plant.hpp"
#endif
#include "kbc/sim/sweep.hpp"

namespace kbc::python {

using namespace kbc::sim;  // the scenario runner

namespace {

using Texts = std::vector<std::pair<std::string, std::string>>;  // (KEY.PATH, YAML text)

std::vector<Override> overrides_of(const Texts& sets, long steps) {
  std::vector<Override> overrides;
  for (const auto& [path, value] : sets) overrides.push_back({path, value, "set={'" + path + "': " + value + "}"});
  if (steps > 0) overrides.push_back({"steps", std::to_string(steps), "steps=" + std::to_string(steps)});
  return overrides;
}

// One trace.csv column: numbers (an empty field is NaN) or, for axis and fault, text.
struct Column {
  std::string name;
  std::vector<double> numbers;
  std::vector<std::string> texts;
  bool text = false;
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += line[++i];
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// trace.csv as kbc run --out writes it, by column.
std::vector<Column> trace_columns(const RunReport& report) {
  std::ostringstream csv;
  write_trace_csv(csv, report);
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);
  std::vector<Column> columns;
  for (auto& name : split_csv_line(line)) {
    Column c;
    c.name = name;
    c.text = name == "axis" || name == "fault";
    columns.push_back(std::move(c));
  }
  while (std::getline(in, line)) {
    const auto fields = split_csv_line(line);
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string field = i < fields.size() ? fields[i] : "";
      if (columns[i].text) columns[i].texts.push_back(field);
      else columns[i].numbers.push_back(field.empty() ? std::nan("") : std::strtod(field.c_str(), nullptr));
    }
  }
  return columns;
}

struct RunOutcome {
  std::string summary_json;
  std::vector<Column> trace;
  std::vector<std::string> warnings;
  std::string diagnostics;
  std::string explanation;
  std::string write_error;  // the checkpoint could not be written: "PATH: error: ..."
};

// kbc run's --checkpoint FILE --checkpoint-every N and --resume FILE (empty paths: none).
struct CheckpointArgs {
  std::string path;
  long every = 0;
  std::string resume;
};

RunOutcome run(const std::string& path, const Texts& sets, long steps, const std::string& save_learned_path,
               const std::string& load_learned_path, long explain_step, int explain_axis, const std::string& why_not,
               const CheckpointArgs& checkpoints) {
  RunOutcome outcome;
  Diagnostics diagnostics;
  {
    py::gil_scoped_release unlocked;
    auto scenario = load_scenario(path, overrides_of(sets, steps), diagnostics);
    // As cmd_run.cpp does: the key hashes the file, each --set PATH=VALUE and --steps, so that a checkpoint of
    // kbc run resumes here and one written here resumes under kbc run.
    std::vector<std::string> set_texts;
    for (const auto& [key, value] : sets) set_texts.push_back(key + "=" + value);
    CheckpointKey key;
    if (scenario) key = checkpoint_key(*scenario, scenario_hash(path, set_texts, steps).value_or(0));
    std::optional<Checkpoint> resumed;
    if (scenario && !checkpoints.resume.empty() &&
        !(resumed = read_checkpoint(checkpoints.resume, key, scenario->steps, diagnostics)))
      scenario.reset();
    WriteStatus checkpointed;
    std::string unsaved;  // why a checkpoint could not be made
    if (scenario) {
      RunOptions options;
      if (resumed)
        options.resume = [&](RunSnapshot& snapshot, Diagnostics& d) {
          return restore_checkpoint(*resumed, snapshot, d);
        };
      if (!checkpoints.path.empty())
        options.checkpoint = [&](const RunSnapshot& snapshot) {
          if (snapshot.cursor.next % checkpoints.every != 0) return true;
          const auto contents = checkpoint_contents(key, snapshot, unsaved);
          if (!contents) return false;
          checkpointed = write_file_atomically(checkpoints.path, *contents);
          return static_cast<bool>(checkpointed);
        };
      std::optional<LearnedKnowledge> learned;
      if (!load_learned_path.empty()) {
        learned = load_learned(load_learned_path, *scenario->rules, scenario->parameters, scenario->subsystem->axes(),
                               diagnostics);
        if (!learned) scenario.reset();
      }
      if (scenario && explain_step >= 0) {
        if (explain_axis < 0 || explain_axis >= scenario->subsystem->axes())
          diagnostics.error({path, 0, 0}, "explain: the scenario has no axis " + std::to_string(explain_axis));
        if (!why_not.empty() && !scenario->rules->find_rule(why_not))
          diagnostics.error({path, 0, 0}, "explain: the rule base has no rule '" + why_not + "'");
        if (explain_step >= scenario->steps)
          diagnostics.error({path, 0, 0}, "explain: the run has samples 0.." + std::to_string(scenario->steps - 1));
        if (diagnostics.has_errors()) scenario.reset();
      }
      std::optional<RunReport> report;
      WriteStatus saved;
      if (scenario) {
        const Scenario& s = *scenario;
        options.before_step = [&](long k, Controller& c) {
          if (k == 0 && learned) apply_learned(*learned, c);
          if (k == explain_step) c.engine().set_tracing(true);
        };
        if (explain_step >= 0) {
          options.stop_after = explain_step;
          options.after_step = [&](long k, Controller& c) {
            if (k != explain_step) return;
            std::ostringstream out;
            ExplainRequest request{k, explain_axis,
                                   why_not.empty() ? std::nullopt : std::optional<std::string>(why_not)};
            explain_sample(out, c, request, s.subsystem->axis_name(explain_axis), s.trajectory->value(explain_axis, k),
                           s.trajectory->value(explain_axis, k + s.predictor.horizon), c.last_output(explain_axis));
            outcome.explanation = out.str();
          };
        }
        if (!save_learned_path.empty())
          options.after_run = [&](Controller& c) { saved = save_learned(save_learned_path, c, s.parameters); };
        report = run_scenario(s, options, diagnostics);
      }
      if (report) {
        if (!saved) diagnostics.error({save_learned_path, 0, 0}, saved.message);
        if (!unsaved.empty())
          diagnostics.error({checkpoints.path, 0, 0}, "this run cannot be checkpointed: " + unsaved);
        if (!checkpointed) outcome.write_error = checkpointed.message;
        outcome.summary_json = summary_json(*report);
        outcome.trace = trace_columns(*report);
        outcome.warnings = run_warnings(*report);
      }
    }
  }
  if (!outcome.write_error.empty()) {
    PyErr_SetString(PyExc_OSError, outcome.write_error.c_str());
    throw py::error_already_set();
  }
  if (outcome.summary_json.empty() || diagnostics.has_errors())
    raise_load_error(diagnostics, path + ": error: the scenario could not be run");
  outcome.diagnostics = diagnostics.format();
  return outcome;
}

py::dict trace_dict(const std::vector<Column>& columns) {
  py::dict trace;
  for (const Column& c : columns) {
    if (c.text) trace[py::str(c.name)] = py::array(py::cast(c.texts));
    else trace[py::str(c.name)] = py::array_t<double>(static_cast<py::ssize_t>(c.numbers.size()), c.numbers.data());
  }
  return trace;
}

// The grid as the sweep runs it, its names resolved against the scenario's rule base and every value
// checked on its own (as kbc sweep does before it runs anything).
std::vector<GridAxis> prepare_grid(const std::string& path,
                                   const std::vector<std::pair<std::string, std::vector<std::string>>>& axes,
                                   const Texts& sets, long steps) {
  std::vector<GridAxis> grid;
  for (const auto& [name, values] : axes) {
    if (values.empty()) throw py::value_error("sweep: grid['" + name + "'] has no values");
    grid.push_back({name, name, values});
  }
  if (grid_points(grid) == 0)
    throw py::value_error("sweep: the grid has " + grid_size_text(grid) + " points; at most " +
                          std::to_string(max_sweep_points));
  const auto overrides = overrides_of(sets, steps);
  Diagnostics diagnostics;
  {
    py::gil_scoped_release unlocked;
    auto base = load_scenario(path, overrides, diagnostics);
    if (base) {
      resolve_grid_paths(grid, *base->rules);
      std::set<std::string> paths;
      for (const auto& axis : grid)
        if (!paths.insert(axis.path).second)
          diagnostics.error({"grid", 0, 0}, axis.name + " sets " + axis.path + " twice");
      for (const auto& axis : grid)
        for (const auto& value : axis.values) {
          std::vector<Override> one = overrides;
          one.push_back(grid_override(axis, value));
          Diagnostics d;
          if (!load_scenario(path, one, d)) diagnostics.append(d);
        }
    }
  }
  if (diagnostics.has_errors())
    raise_load_error(diagnostics, path + ": error: the sweep's scenario could not be loaded");
  return grid;
}

std::string run_points(const std::string& path, const std::vector<GridAxis>& grid, const Texts& sets, long steps,
                       unsigned jobs) {
  SweepOptions options;
  options.overrides = overrides_of(sets, steps);
  options.jobs = std::max(1u, jobs);
  py::gil_scoped_release unlocked;
  return sweep_json(run_sweep(path, grid, options));
}

}  // namespace

void bind_scenario(py::module_& m) {
#ifdef KBC_HAVE_MUJOCO
  use_mujoco_arm();  // plant type 'mujoco', as the kbc program has it
#endif
  m.def(
      "_run",
      [](const std::string& path, const Texts& sets, long steps, const std::string& save_learned_path,
         const std::string& load_learned_path, long explain_step, int explain_axis, const std::string& why_not,
         const std::string& checkpoint, long checkpoint_every, const std::string& resume) {
        RunOutcome outcome = run(path, sets, steps, save_learned_path, load_learned_path, explain_step, explain_axis,
                                 why_not, {checkpoint, checkpoint_every, resume});
        return py::make_tuple(outcome.summary_json, trace_dict(outcome.trace), outcome.warnings, outcome.diagnostics,
                              outcome.explanation);
      },
      py::arg("scenario"), py::arg("sets"), py::arg("steps"), py::arg("save_learned"), py::arg("load_learned"),
      py::arg("explain_step"), py::arg("explain_axis"), py::arg("why_not"), py::arg("checkpoint"),
      py::arg("checkpoint_every"), py::arg("resume"));

  m.def(
      "_prepare_grid",
      [](const std::string& path, const std::vector<std::pair<std::string, std::vector<std::string>>>& axes,
         const Texts& sets, long steps) {
        std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> out;
        for (const auto& a : prepare_grid(path, axes, sets, steps)) out.emplace_back(a.name, a.path, a.values);
        return out;
      },
      py::arg("scenario"), py::arg("grid"), py::arg("sets"), py::arg("steps"));

  // The whole grid on `jobs` threads (kbc sweep's table as JSON), or, with single-valued axes, one point.
  m.def(
      "_sweep_json",
      [](const std::string& path,
         const std::vector<std::tuple<std::string, std::string, std::vector<std::string>>>& axes, const Texts& sets,
         long steps, unsigned jobs) {
        std::vector<GridAxis> grid;
        for (const auto& [name, resolved, values] : axes) grid.push_back({name, resolved, values});
        return run_points(path, grid, sets, steps, jobs);
      },
      py::arg("scenario"), py::arg("grid"), py::arg("sets"), py::arg("steps"), py::arg("jobs"));

  // Learned knowledge of a Python-stepped controller (the file kbc run --save-learned writes).
  m.def(
      "_save_learned",
      [](const ControllerHandle& h, const std::string& path) {
        const WriteStatus status = save_learned(path, *h.controller, h.initial);
        if (!status) throw py::value_error(status.message);
      },
      py::arg("controller"), py::arg("path"));
  m.def(
      "_load_learned",
      [](ControllerHandle& h, const std::string& path) {
        Diagnostics diagnostics;
        std::vector<ParameterValue> current = h.initial;
        for (std::size_t i = 0; i < current.size(); ++i)
          current[i].value = h.controller->engine().parameter(static_cast<int>(i));
        auto knowledge = load_learned(path, *h.rules, current, h.controller->axes(), diagnostics);
        if (!knowledge) raise_load_error(diagnostics, path + ": error: not a learned file for this rule base");
        apply_learned(*knowledge, *h.controller);
      },
      py::arg("controller"), py::arg("path"));
  m.def(
      "_explain",
      [](const ControllerHandle& h, int axis, const std::string& why_not) {
        if (axis < 0 || axis >= h.controller->axes()) throw py::index_error("explain: no axis " + std::to_string(axis));
        if (h.last_k < 0) throw py::value_error("explain: the controller has not stepped yet");
        if (!h.controller->engine().trace().enabled())
          throw py::value_error("explain: the last step was not traced: create the Controller with trace=True");
        if (!why_not.empty() && !h.rules->find_rule(why_not))
          throw py::key_error("explain: the rule base has no rule '" + why_not + "'");
        std::ostringstream out;
        ExplainRequest request{h.last_k, axis, why_not.empty() ? std::nullopt : std::optional<std::string>(why_not)};
        explain_sample(out, *h.controller, request, "axis " + std::to_string(axis), h.last_desired[axis],
                       h.last_target[axis], h.controller->last_output(axis));
        return out.str();
      },
      py::arg("controller"), py::arg("axis"), py::arg("why_not"));
}

}  // namespace kbc::python
