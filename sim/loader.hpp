// Scenario files (YAML, scenarios/README.md) to a checked Scenario.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

#include "sim/scenario.hpp"

namespace ava {

/// One bad-input report: "file:line:column: what was expected".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_, column_;
  std::string message_;
};

/// Reads, parses and checks a scenario file. Throws ScenarioError, never
/// returns a partly filled Scenario.
Scenario load_scenario(const std::string& path);

/// The same from text already in memory; `path` is used for messages and to
/// resolve mesh files.
Scenario load_scenario_text(std::string_view text, const std::string& path);

/// SHA-256 of `bytes` as 64 lowercase hex digits (Scenario::sha256).
std::string sha256_hex(std::string_view bytes);

}  // namespace ava
