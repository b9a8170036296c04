// Formatting and collection of load diagnostics.
#include "kbc/rules/diagnostics.hpp"

namespace kbc {

std::string Diagnostic::format() const {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    out += ':' + std::to_string(where.line);
    if (where.column > 0) out += ':' + std::to_string(where.column);
  }
  out += severity == Severity::error ? ": error: " : ": warning: ";
  out += message;
  return out;
}

void Diagnostics::error(const SourceLocation& where, std::string message) {
  items_.push_back({Severity::error, where, std::move(message)});
  ++errors_;
}

void Diagnostics::warning(const SourceLocation& where, std::string message) {
  items_.push_back({Severity::warning, where, std::move(message)});
}

void Diagnostics::missing_input(const SourceLocation& where, std::string message) {
  error(where, std::move(message));
  missing_ = true;
}

void Diagnostics::append(const Diagnostics& other) {
  for (const auto& d : other.items_) items_.push_back(d);
  errors_ += other.errors_;
  missing_ = missing_ || other.missing_;
}

LoadFailure Diagnostics::failure() const {
  if (missing_) return LoadFailure::missing;
  return errors_ > 0 ? LoadFailure::invalid : LoadFailure::none;
}

std::string Diagnostics::format() const {
  std::string out;
  for (const auto& d : items_) out += d.format() + '\n';
  return out;
}

}  // namespace kbc
