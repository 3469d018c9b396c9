// Helpers shared by the host tests.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>
#include <vector>

#include "hycol/error.hpp"

namespace hycol::test {

// Folder of example-robot-data in ../shared, or "" when it is missing.
std::string example_robot_data_dir();
// True when running in CI (CI=true): missing shared data is then a failure.
bool in_ci();

std::string source_path(const std::string& relative);  // inside the repository
std::string data_path(const std::string& relative);    // inside tests/data
std::string solo12_config();                           // host/robots/solo12/robot.yaml
std::string bundled_config();                          // the bundled robot's robot.yaml

struct CliResult {
  int exit_code;
  std::string out;
  std::string err;
};
// Runs the hycol binary with `args` (no shell quoting needed for plain words),
// with `env` ("NAME=value" each) added to its environment.
CliResult run_cli(const std::vector<std::string>& args, const std::vector<std::string>& env = {});

// A fresh empty folder under the test temp dir.
std::string temp_dir(const std::string& name);
void write_file(const std::string& path, const std::string& content);
std::string read_file(const std::string& path);  // "" when missing
std::string sci(double x);  // "%.3g", for RecordProperty (std::to_string prints 6 fixed decimals)

// The message of the InputError that `f` throws ("" and a test failure if it
// throws nothing or something else).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const hycol::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an hycol::InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected an hycol::InputError";
  return "";
}

}  // namespace hycol::test

// Skips outside CI, fails inside CI: shared data is never silently absent there.
#define HYCOL_REQUIRE_SHARED()                                                              \
  do {                                                                                      \
    if (::hycol::test::example_robot_data_dir().empty()) {                                  \
      if (::hycol::test::in_ci()) FAIL() << "CI=true but shared data is missing: " HYCOL_SHARED_DIR; \
      GTEST_SKIP() << "shared data missing: " HYCOL_SHARED_DIR;                             \
    }                                                                                       \
  } while (0)
