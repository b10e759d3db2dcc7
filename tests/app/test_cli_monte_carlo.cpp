// End-to-end test of `ava run --runs N --jobs J`: the built executable as a
// child process (no DISPLAY, stdin from /dev/null), as in test_cli.cpp, whose
// small process helpers are copied here.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/app/cli_process.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

const fs::path kSource = AVA_SOURCE_DIR;
const fs::path kAva = fs::path(AVA_BINARY_DIR) / "app" / "ava";
const std::string kRoad = "scenarios/road_crossing.yaml";

using Result = ava::testing::ProcessResult;

std::string slurp(const fs::path& p) { return ava::testing::slurp_file(p); }

class CliMonteCarlo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    tmp_ = fs::temp_directory_path() / ("ava_test_cli_mc_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_ / ".io");
    ASSERT_TRUE(fs::exists(kAva)) << kAva << " is missing: build the 'ava' target first";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }

  Result ava(const std::vector<std::string>& args) {
    const std::string n = std::to_string(++runs_);
    return ava::testing::run_process(kAva, args, kSource, tmp_ / ".io", n);
  }

  fs::path tmp_;
  int runs_ = 0;
};

TEST_F(CliMonteCarlo, RunsWriteTheMonteCarloFilesOnly) {
  const fs::path out = tmp_ / "mc";
  const Result r = ava({"run", kRoad, "--out", out.string(), "--runs", "4", "--jobs", "2", "--object-contrast", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"monte_carlo.csv", "monte_carlo.json"}));
  const std::string csv = slurp(out / "monte_carlo.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "metric,runs,mean,sd,ci95_low,ci95_high,min,max");
  EXPECT_NE(csv.find("\ncritical_events.car_close.unattended,4,"), std::string::npos);
  const std::string json = slurp(out / "monte_carlo.json");
  EXPECT_NE(json.find("\"runs\": 4,"), std::string::npos);
  EXPECT_NE(json.find("\"event\": \"car_close\""), std::string::npos);
}

TEST_F(CliMonteCarlo, BadSetExits2WithOneLineAndNoOutput) {
  const fs::path out = tmp_ / "bad";
  const Result r = ava({"run", kRoad, "--out", out.string(), "--runs", "2", "--object-contrast", "--quiet", "--set",
                        "agents.bob.distractibility=0.1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--set agents.bob.distractibility=0.1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
