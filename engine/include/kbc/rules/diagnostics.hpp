// Diagnostics for everything kbc loads: one `FILE:LINE:COL: error: MESSAGE` per problem, all problems.
// The loaders (RuleBase::load_file, Controller::create, ...) report through a Diagnostics instead of
// throwing: they return nullptr (or nullopt) and the caller prints format() and decides by failure()
// whether the input was missing (exit 66 in the CLI) or invalid (65). Warnings do not make has_errors().
#pragma once

#include <string>
#include <vector>

namespace kbc {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
};

enum class Severity { error, warning };

struct Diagnostic {
  Severity severity = Severity::error;
  SourceLocation where;
  std::string message;
  std::string format() const;  // "FILE:LINE:COL: error: MESSAGE"
};

// Why loading failed, as far as the exit code is concerned.
enum class LoadFailure { none, invalid, missing };

class Diagnostics {
 public:
  void error(const SourceLocation& where, std::string message);
  void warning(const SourceLocation& where, std::string message);
  void missing_input(const SourceLocation& where, std::string message);
  void append(const Diagnostics& other);

  bool has_errors() const { return errors_ > 0; }
  LoadFailure failure() const;
  const std::vector<Diagnostic>& items() const { return items_; }
  std::string format() const;  // one line per diagnostic

 private:
  std::vector<Diagnostic> items_;
  int errors_ = 0;
  bool missing_ = false;
};

}  // namespace kbc
