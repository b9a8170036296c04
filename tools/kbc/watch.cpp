// Live reload of the rule file (see watch.hpp).
#include "watch.hpp"

namespace kbc {

RuleWatcher::RuleWatcher(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  seen_ = std::filesystem::last_write_time(path_, ec);
}

bool RuleWatcher::poll(Controller& controller, long sample, std::ostream& diagnostics) {
  std::error_code ec;
  const auto now = std::filesystem::last_write_time(path_, ec);
  if (ec || now == seen_) return false;
  seen_ = now;
  Diagnostics d;
  auto rules = RuleBase::load_file(path_, d);
  if (rules && controller.reload(rules, d)) {
    ++accepted_;
    diagnostics << d.format() << path_ << ": reloaded before sample " << sample << "\n";
    return true;
  }
  ++rejected_;
  diagnostics << d.format() << path_ << ": edit rejected before sample " << sample << "; the previous rule base keeps running\n";
  return false;
}

}  // namespace kbc
