// Live reload of the rule file (see watch.hpp).
#include "watch.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

namespace kbc {

RuleWatcher::RuleWatcher(std::string path, double settle, std::function<double()> clock)
    : path_(std::move(path)), settle_(settle), clock_(std::move(clock)) {
  if (!clock_)
    clock_ = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  loaded_ = stat();
}

std::optional<RuleWatcher::Stamp> RuleWatcher::stat() const {
  std::error_code size_error, time_error;
  Stamp s{std::filesystem::file_size(path_, size_error), std::filesystem::last_write_time(path_, time_error)};
  if (size_error || time_error) return std::nullopt;
  return s;
}

std::optional<std::string> RuleWatcher::read() const {
  std::ifstream in(path_, std::ios::binary);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) return std::nullopt;
  return text.str();
}

bool RuleWatcher::poll(Controller& controller, long sample, std::ostream& diagnostics) {
  const auto stamp = stat();
  if (!stamp) {
    if (!missing_)
      diagnostics << path_ << ": deleted or unreadable before sample " << sample
                  << "; the previous rule base keeps running, and the file is loaded when it is back\n";
    missing_ = true;
    loaded_.reset();
    pending_.reset();
    return false;
  }
  missing_ = false;
  if (!pending_ && loaded_ && *stamp == *loaded_) return false;  // unchanged: the cheap common case
  const double now = clock_();
  if (pending_ && pending_->stamp == *stamp && now - pending_->seen_at < settle_) return false;
  const auto text = read();
  if (!text) return false;  // gone since the stat: the next poll says so
  const std::size_t hash = std::hash<std::string>{}(*text);
  if (!pending_ || !(pending_->stamp == *stamp) || pending_->hash != hash) {  // changed (again): wait for it to settle
    pending_ = Pending{*stamp, hash, now};
    return false;
  }
  pending_.reset();  // the same size, time and content as a poll at least `settle` ago: complete
  loaded_ = stamp;
  Diagnostics d;
  auto rules = RuleBase::load_string(*text, path_, d);
  if (rules && controller.reload(rules, d)) {
    ++accepted_;
    diagnostics << d.format() << path_ << ": reloaded before sample " << sample << "\n";
    return true;
  }
  ++rejected_;
  diagnostics << d.format() << path_ << ": edit rejected before sample " << sample
              << "; the previous rule base keeps running\n";
  return false;
}

}  // namespace kbc
