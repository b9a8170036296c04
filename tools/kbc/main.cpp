// The kbc command-line program: run and validate scenarios and rule bases.
// Results on stdout, diagnostics on stderr; exit codes per DESIGN.md (0, 1, 64, 65, 66, 70).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "explain.hpp"
#include "report.hpp"
#include "rule_test.hpp"
#include "runner.hpp"
#include "scenario.hpp"
#include "yaml/yaml_reader.hpp"

namespace {

constexpr int exit_ok = 0, exit_usage = 64, exit_invalid = 65, exit_missing = 66, exit_internal = 70,
              exit_cannot_create = 73;

int exit_for(const kbc::Diagnostics& d) {
  std::cerr << d.format();
  switch (d.failure()) {
    case kbc::LoadFailure::missing: return exit_missing;
    case kbc::LoadFailure::invalid: return exit_invalid;
    case kbc::LoadFailure::none: return exit_ok;
  }
  return exit_internal;
}

struct RunArgs {
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  long steps = 0;
  std::string format = "text";
};

int run_command(const RunArgs& args) {
  std::vector<kbc::Override> overrides;
  for (const auto& s : args.sets) {
    auto o = kbc::parse_override(s);
    if (!o) {
      std::cerr << "kbc run: --set takes KEY.PATH=VALUE, got '" << s << "'\n";
      return exit_usage;
    }
    overrides.push_back(*o);
  }
  if (args.steps > 0) overrides.push_back({"steps", std::to_string(args.steps)});
  kbc::Diagnostics diagnostics;
  auto scenario = kbc::load_scenario(args.scenario, overrides, diagnostics);
  if (!scenario) return exit_for(diagnostics);
  std::cerr << diagnostics.format();  // warnings
  spdlog::info("scenario {}: {} steps, rule base {}", scenario->name, scenario->steps, scenario->rules->source_file);
  auto report = kbc::run_scenario(*scenario, {}, diagnostics);
  if (!report) return exit_for(diagnostics);
  if (args.format == "json") std::cout << kbc::summary_json(*report) << "\n";
  else kbc::print_summary_table(std::cout, *report);
  if (!args.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.out_dir, ec);
    std::ofstream summary(args.out_dir + "/summary.json"), trace(args.out_dir + "/trace.csv");
    if (ec || !summary || !trace) {
      std::cerr << args.out_dir << ": error: cannot write the output directory\n";
      return exit_cannot_create;
    }
    summary << kbc::summary_json(*report) << "\n";
    kbc::write_trace_csv(trace, *report);
    spdlog::info("wrote {}/summary.json and {}/trace.csv", args.out_dir, args.out_dir);
  }
  return exit_ok;
}

// A rule file has a top-level `rules:` list; anything else is read as a scenario.
bool looks_like_rule_base(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("rules:", 0) == 0) return true;
  return false;
}

int validate_command(const std::vector<std::string>& files) {
  int worst = exit_ok;
  for (const auto& file : files) {
    kbc::Diagnostics diagnostics;
    bool ok;
    if (looks_like_rule_base(file)) ok = kbc::RuleBase::load_file(file, diagnostics) != nullptr;
    else ok = kbc::load_scenario(file, {}, diagnostics).has_value();
    const int code = exit_for(diagnostics);
    if (ok) std::cout << file << ": ok\n";
    if (code == exit_missing || (code == exit_invalid && worst != exit_missing)) worst = code;
  }
  return worst;
}

struct ExplainArgs {
  std::string scenario;
  std::vector<std::string> sets;
  long step = 0;
  std::string axis = "0";
  std::string why_not;
};

int explain_command(const ExplainArgs& args) {
  std::vector<kbc::Override> overrides;
  for (const auto& s : args.sets) {
    auto o = kbc::parse_override(s);
    if (!o) {
      std::cerr << "kbc explain: --set takes KEY.PATH=VALUE, got '" << s << "'\n";
      return exit_usage;
    }
    overrides.push_back(*o);
  }
  kbc::Diagnostics diagnostics;
  auto scenario = kbc::load_scenario(args.scenario, overrides, diagnostics);
  if (!scenario) return exit_for(diagnostics);
  if (args.step < 0 || args.step >= scenario->steps) {
    std::cerr << "kbc explain: --step must be between 0 and " << scenario->steps - 1 << "\n";
    return exit_usage;
  }
  kbc::ExplainRequest request;
  request.step = args.step;
  int axis = -1;
  for (int a = 0; a < scenario->subsystem->axes(); ++a)
    if (scenario->subsystem->axis_name(a) == args.axis || std::to_string(a) == args.axis) axis = a;
  if (axis < 0) {
    std::cerr << "kbc explain: no axis '" << args.axis << "'\n";
    return exit_usage;
  }
  request.axis = axis;
  if (!args.why_not.empty()) {
    if (!scenario->rules->find_rule(args.why_not)) {
      std::cerr << "kbc explain: the rule base has no rule '" << args.why_not << "'\n";
      return exit_usage;
    }
    request.why_not = args.why_not;
  }
  kbc::RunOptions options;
  options.stop_after = args.step;
  std::vector<double> y(scenario->subsystem->axes());
  options.before_step = [&](long k, kbc::Controller& c) { if (k == args.step) c.engine().set_tracing(true); };
  options.after_step = [&](long k, kbc::Controller& c) {
    if (k != args.step) return;
    const auto& xd = *scenario->trajectory;
    kbc::explain_sample(std::cout, c, request, scenario->subsystem->axis_name(axis), xd.value(axis, k),
                        xd.value(axis, k + scenario->predictor.horizon), c.last_output(axis));
  };
  if (!kbc::run_scenario(*scenario, options, diagnostics)) return exit_for(diagnostics);
  return exit_ok;
}

int test_command(const std::vector<std::string>& files) {
  kbc::RuleTestSummary total;
  int worst = exit_ok;
  for (const auto& file : files) {
    kbc::Diagnostics diagnostics;
    const auto summary = kbc::run_rule_tests(file, std::cout, diagnostics);
    if (diagnostics.has_errors()) {
      const int code = exit_for(diagnostics);
      if (code == exit_missing || worst == exit_ok || worst == 1) worst = code;
    }
    total.passed += summary.passed;
    total.failed += summary.failed;
  }
  std::cout << total.passed << " passed, " << total.failed << " failed\n";
  if (worst != exit_ok) return worst;
  return total.failed > 0 ? 1 : exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kbc: hierarchical knowledge-based control (a rule engine that modifies a servo's reference)"};
  app.set_version_flag("--version", std::string("kbc 0.1.0"));
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  kbc run scenarios/paper_linear_sine.yaml\n"
      "  kbc run scenarios/paper_linear_sine.yaml --set predictor.type=oracle --format json\n"
      "  kbc run scenarios/paper_linear_step.yaml --out out/step --set controller.parameters.K=0.5\n"
      "  kbc validate rules/paper.yaml scenarios/*.yaml\n"
      "  kbc test tests/rules/*.yaml\n"
      "Exit codes: 0 ok, 1 check failed, 64 usage, 65 invalid file, 66 missing file, 70 internal error");
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();

  RunArgs run;
  auto* run_cmd = app.add_subcommand("run", "Run a scenario: baseline vs knowledge-based controller");
  run_cmd->footer("Examples:\n  kbc run scenarios/paper_linear_sine.yaml\n"
                  "  kbc run scenarios/paper_linear_noise.yaml --out out/noise --format json\n"
                  "  kbc run scenarios/paper_linear_ramp.yaml --set controller.parameters.eps=0.001 --steps 2000");
  run_cmd->add_option("scenario", run.scenario, "Scenario YAML file")->required();
  run_cmd->add_option("--out", run.out_dir, "Write summary.json and trace.csv into this directory");
  run_cmd->add_option("--set", run.sets, "Override a scenario key: KEY.PATH=VALUE (repeatable)");
  run_cmd->add_option("--steps", run.steps, "Number of samples (overrides the scenario's steps)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--format", run.format, "text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  run_cmd->add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  std::vector<std::string> files;
  auto* validate_cmd = app.add_subcommand("validate", "Check rule bases and scenarios without running them");
  validate_cmd->footer("Examples:\n  kbc validate rules/paper.yaml\n  kbc validate scenarios/*.yaml");
  validate_cmd->add_option("files", files, "Rule or scenario files")->required();

  ExplainArgs explain;
  auto* explain_cmd = app.add_subcommand("explain", "Explain one sample: the firings, proofs and values, or why a rule did not fire");
  explain_cmd->footer("Examples:\n  kbc explain scenarios/paper_linear_sine.yaml --step 150\n"
                      "  kbc explain scenarios/paper_linear_sine.yaml --step 150 --why-not increase\n"
                      "  kbc explain scenarios/paper_robot_inaccurate_sine.yaml --step 40 --axis q2");
  explain_cmd->add_option("scenario", explain.scenario, "Scenario YAML file")->required();
  explain_cmd->add_option("--step", explain.step, "The sample k to explain")->required();
  explain_cmd->add_option("--axis", explain.axis, "Axis name or index (default 0)");
  explain_cmd->add_option("--why-not", explain.why_not, "Explain why this rule did not fire");
  explain_cmd->add_option("--set", explain.sets, "Override a scenario key: KEY.PATH=VALUE (repeatable)");

  std::vector<std::string> test_files;
  auto* test_cmd = app.add_subcommand("test", "Run YAML rule tests: given facts, expect these firings and slot values");
  test_cmd->footer("Examples:\n  kbc test tests/rules/*.yaml\n"
                   "Exit codes: 0 all passed, 1 a test failed, 65 an invalid test file, 66 a missing one");
  test_cmd->add_option("files", test_files, "Rule test files")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_usage;
  }
  spdlog::set_default_logger(spdlog::default_logger());
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("kbc: %l: %v");
  try {
    if (*run_cmd) return run_command(run);
    if (*validate_cmd) return validate_command(files);
    if (*test_cmd) return test_command(test_files);
    if (*explain_cmd) return explain_command(explain);
  } catch (const std::exception& e) {
    std::cerr << "kbc: internal error: " << e.what() << "\n";
    return exit_internal;
  }
  return exit_usage;
}
