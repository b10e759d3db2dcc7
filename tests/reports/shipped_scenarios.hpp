// The shipped scenario files the fidelity suites run over many seeds.
#pragma once
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace ava::testing {

/// Every scenarios/*.yaml and scenarios/load/*.yaml but the expectation files, sorted.
inline std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> out;
  for (const char* dir : {"/scenarios", "/scenarios/load"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(AVA_SOURCE_DIR) + dir)) {
      const std::string p = e.path().string();
      if (e.path().extension() == ".yaml" && p.find(".expect.") == std::string::npos) out.push_back(p);
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ava::testing
