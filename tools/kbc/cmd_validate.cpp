// kbc validate: check rule bases and scenarios without running them.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kbc/plants/arx_servo.hpp"
#include "kbc/sim/certify.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/learned.hpp"
#include "kbc/sim/loop_check.hpp"

namespace kbc::cli {

namespace {

// A rule file has a top-level `rules:` list; anything else is read as a scenario (whose loader also
// says when the file looks like a rule base after all). Only a regular file's first 1 MiB is looked at:
// a device such as /dev/zero never ends.
bool looks_like_rule_base(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path);
  std::string line;
  std::size_t read = 0;
  while (read < (1u << 20) && std::getline(in, line)) {
    read += line.size() + 1;
    if (line.rfind("rules:", 0) == 0) return true;
  }
  return false;
}

// A linear plant is known exactly: say when the horizon cannot see the loop's delay, or when the d-step
// inverse the search computes is unstable (the supervision rules then have to catch it at run time).
void warn_about_loop(const Scenario& scenario, Diagnostics& diagnostics) {
  if (!dynamic_cast<const ArxServo*>(scenario.subsystem.get())) return;
  const int horizon = scenario.predictor.horizon;
  for (const LoopCheck& c : check_loop(*scenario.subsystem, horizon)) {
    const std::string axis = scenario.subsystem->axis_name(c.axis);
    if (c.delay > horizon)
      diagnostics.warning({scenario.file, 0, 0}, "axis " + axis + ": the loop's delay is " + std::to_string(c.delay) +
                                                     " samples but predictor.horizon is " + std::to_string(horizon) +
                                                     ": the search cannot see what a reference does; set horizon >= " +
                                                     std::to_string(c.delay));
    else if (!c.inverse_stable)
      diagnostics.warning({scenario.file, 0, 0}, "axis " + axis + ": the loop's " + std::to_string(horizon) +
                                                     "-step inverse is unstable (a zero outside the unit circle): an "
                                                     "exact search would drive the augment from bound to bound; a "
                                                     "longer horizon may make it stable");
  }
}

// Whether `checkpoint` (kbc run --checkpoint) resumes a run of `scenario` (with no --set or --steps), as
// kbc run --resume would: its header, its payload's hash, and its state read into the run (which then stops).
bool check_checkpoint(const std::string& file, const Scenario& scenario, const std::string& checkpoint,
                      Diagnostics& diagnostics) {
  const CheckpointKey key = checkpoint_key(scenario, scenario_hash(file, {}, 0).value_or(0));
  const auto read = read_checkpoint(checkpoint, key, scenario.steps, diagnostics);
  if (!read) return false;
  RunOptions options;
  options.resume = [&](RunSnapshot& snapshot, Diagnostics& d) { return restore_checkpoint(*read, snapshot, d); };
  options.checkpoint = [](const RunSnapshot&) { return false; };  // one sample: enough to know it runs
  return run_scenario(scenario, options, diagnostics).has_value();
}

// `learned`: a learned file (kbc run --load-learned) to check against each scenario, as a run would load it.
int validate(const std::vector<std::string>& files, const std::string& learned, const std::string& checkpoint) {
  int worst = exit_ok;
  for (const auto& file : files) {
    Diagnostics diagnostics;
    std::shared_ptr<const RuleBase> rules;
    bool ok;
    if (looks_like_rule_base(file)) {
      if (!learned.empty() || !checkpoint.empty()) {
        std::cerr << "kbc validate: " << (learned.empty() ? "--checkpoint" : "--learned")
                  << " is checked against a scenario, and " << file << " is a rule file\n";
        return exit_usage;
      }
      ok = (rules = RuleBase::load_file(file, diagnostics)) != nullptr;
    } else {
      auto scenario = load_scenario(file, {}, diagnostics);
      ok = scenario.has_value();
      if (scenario) warn_about_loop(*scenario, diagnostics);
      if (scenario && !learned.empty())
        ok = load_learned(learned, *scenario->rules, scenario->parameters, scenario->subsystem->axes(), diagnostics)
                 .has_value();
      if (ok && !checkpoint.empty()) ok = check_checkpoint(file, *scenario, checkpoint, diagnostics);
    }
    const int code = exit_for(diagnostics);
    if (ok)
      std::cout << file << (learned.empty() ? "" : " with " + learned)
                << (checkpoint.empty() ? "" : " from " + checkpoint) << ": ok\n";
    if (rules && certify(*rules, std::cout).failures > 0 && worst == exit_ok) worst = exit_failed;
    if (code == exit_missing || (code == exit_invalid && worst != exit_missing)) worst = code;
  }
  return worst;
}

}  // namespace

void add_validate_command(CLI::App& app, int& exit_code) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto learned = std::make_shared<std::string>();
  auto checkpoint = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("validate", "Check rule bases and scenarios without running them");
  cmd->footer(
      "Examples:\n  kbc validate rules/paper.yaml\n  kbc validate scenarios/*.yaml\n"
      "  kbc validate scenarios/paper_linear_sine_learned.yaml --learned out/sine.learned.yaml\n"
      "  kbc validate scenarios/paper_linear_noise.yaml --checkpoint out/noise.ckpt\n"
      "Exit codes: 0 all valid, 1 a rule moves the augment the wrong way (the certification above), 64 usage (also\n"
      "--learned or --checkpoint with a rule file), 65 a file is invalid (a checkpoint also when it is of another\n"
      "rule base or scenario), 66 a file is missing, 70 internal error");
  cmd->add_option("files", *files, "Rule or scenario files")->required();
  cmd->add_option("--learned", *learned, "Also check this learned file (kbc run --load-learned) against each scenario");
  cmd->add_option("--checkpoint", *checkpoint,
                  "Also check that this checkpoint (kbc run --checkpoint) resumes a run of each scenario");
  cmd->callback([files, learned, checkpoint, &exit_code] { exit_code = validate(*files, *learned, *checkpoint); });
}

}  // namespace kbc::cli
