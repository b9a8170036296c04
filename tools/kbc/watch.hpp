// Live reload for `kbc run --watch`: between two samples, when the rule file changed on disk, load it
// and hand it to the controller. A valid edit takes effect at the next sample, with working memory
// kept where the templates still fit; an invalid one is rejected with its diagnostics and the old
// rule base keeps running. No sample is skipped or run twice: the check happens between samples.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "kbc/control/controller.hpp"

namespace kbc {

class RuleWatcher {
 public:
  explicit RuleWatcher(std::string path);
  // Call between samples. Returns true when a changed file was loaded into the controller.
  bool poll(Controller& controller, long sample, std::ostream& diagnostics);
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }

 private:
  std::string path_;
  std::filesystem::file_time_type seen_{};
  int accepted_ = 0, rejected_ = 0;
};

}  // namespace kbc
