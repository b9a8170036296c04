// The kbc command-line program. Each subcommand lives in its own cmd_*.cpp.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "use_shipped.hpp"

#ifndef KBC_VERSION
#define KBC_VERSION "0.1.0"
#endif
#ifndef KBC_BUILD_TYPE
#define KBC_BUILD_TYPE ""
#endif

extern const char* const kbc_git_commit;  // kbc_git_commit.cpp, written at build time by tools/kbc/version.cmake

namespace {
// CLI11 prints the footer last; kbc's footers hold the examples, so every help leads with them:
// description, examples (and exit codes), then usage, options and subcommands.
class ExamplesFirst : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    std::stringstream out;
    out << make_description(app);
    const std::string footer = make_footer(app);
    if (!footer.empty()) out << "\n" << footer << "\n";
    out << make_usage(app, name) << make_positionals(app) << make_groups(app, mode) << make_subcommands(app, mode);
    return out.str();
  }
};
}  // namespace

int main(int argc, char** argv) {
  using namespace kbc::cli;
  kbc::use_shipped_plants();
  std::signal(SIGXFSZ, SIG_IGN);  // a file over the size limit: the write fails (EFBIG, exit 74), kbc is not killed
  CLI::App app{"kbc: hierarchical knowledge-based control (a rule engine that modifies a servo's reference)"};
  app.formatter(std::make_shared<ExamplesFirst>());  // before the subcommands, which inherit it
  const std::string build_type = *KBC_BUILD_TYPE ? KBC_BUILD_TYPE : "none";
  app.set_version_flag("--version",
                       std::string("kbc ") + KBC_VERSION + "\ncommit " + kbc_git_commit + "\nbuild type " + build_type);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  kbc run scenarios/paper_linear_sine.yaml\n"
      "  kbc run scenarios/paper_linear_sine.yaml --set predictor.type=oracle --format json\n"
      "  kbc run scenarios/paper_linear_step.yaml --out out/step --set controller.parameters.K=0.5\n"
      "  kbc validate rules/paper.yaml scenarios/*.yaml\n"
      "  kbc test tests/rules/*.yaml\n"
      "  kbc explain scenarios/paper_linear_sine.yaml --step 150 --why-not increase\n"
      "  kbc sweep scenarios/paper_linear_sine.yaml --grid K=0.3:0.9:0.1 --grid eps=0.001,0.01 --out out/sweep\n"
      "Exit codes (every subcommand; its --help says which it uses):\n"
      "   0  ok\n"
      "   1  a check or a rule test failed (kbc test, validate's certification, bench --check, run --strict,\n"
      "      a plant output that was not finite)\n"
      "  64  usage: a wrong option or option value (--set, --grid, --steps, --axis, ...)\n"
      "  65  an invalid rule, scenario, trajectory, learned or rule test file\n"
      "  66  an input file is missing or unreadable\n"
      "  70  internal error (a bug in kbc: please report it)\n"
      "  73  an output (--out, --save-learned, -o) cannot be created\n"
      "  74  an I/O error writing an output (a full disk, a closed standard output)");
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.parse_complete_callback([&log_level] {
    spdlog::set_level(spdlog::level::from_str(log_level));
    spdlog::set_pattern("kbc: %l: %v");
  });

  int exit_code = exit_ok;
  add_run_command(app, exit_code);
  add_validate_command(app, exit_code);
  add_test_command(app, exit_code);
  add_explain_command(app, exit_code);
  add_sweep_command(app, exit_code);
  add_bench_command(app, exit_code);
  add_compile_command(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_usage;
  } catch (const std::exception& e) {
    std::cerr << "kbc: internal error: " << e.what() << "\n";
    return exit_internal;
  }
  if (!(std::cout << std::flush)) {
    std::cerr << "kbc: error: cannot write the standard output\n";
    return exit_code == exit_ok ? exit_io_error : exit_code;
  }
  return exit_code;
}
