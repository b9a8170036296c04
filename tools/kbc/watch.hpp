// Live reload for `kbc run --watch` (behaviour: rules/README.md, "Editing a rule base while it runs"). Between
// two samples, a change of the rule file (its size or modification time) is recorded; a later poll at
// least `settle` seconds on that finds the same size, time and content hash loads it into the
// controller (Controller::reload; an invalid file is rejected, the old rules keep running). A deleted
// file is reported once and loaded again when it is back. A poll with nothing pending costs two stat
// calls; the file is read only when it changed or a change is pending.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "kbc/control/controller.hpp"

namespace kbc {

class RuleWatcher {
 public:
  // `clock`: seconds, any epoch (default: the monotonic clock); tests pass their own.
  explicit RuleWatcher(std::string path, double settle = 0.1, std::function<double()> clock = {});
  // Call between samples. Returns true when a changed file was loaded into the controller.
  bool poll(Controller& controller, long sample, std::ostream& diagnostics);
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }

 private:
  struct Stamp {  // what a stat call tells of the file
    std::uintmax_t size = 0;
    std::filesystem::file_time_type time{};
    bool operator==(const Stamp& o) const { return size == o.size && time == o.time; }
  };
  struct Pending {  // a change seen, not loaded yet
    Stamp stamp;
    std::size_t hash = 0;
    double seen_at = 0;
  };
  std::optional<Stamp> stat() const;
  std::optional<std::string> read() const;

  std::string path_;
  double settle_;
  std::function<double()> clock_;
  std::optional<Stamp> loaded_;  // the file as last loaded (or at the start); none while it is missing
  std::optional<Pending> pending_;
  bool missing_ = false;
  int accepted_ = 0, rejected_ = 0;
};

}  // namespace kbc
