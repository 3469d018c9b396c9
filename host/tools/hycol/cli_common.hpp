// Pieces shared by the hycol subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "hycol/robot_config.hpp"

namespace hycol::cli {

// What every subcommand that reads a robot accepts.
struct RobotArgs {
  std::string robot;
  std::vector<std::string> package_paths;
};

void add_robot_args(CLI::App& cmd, RobotArgs& args);
Robot load(const RobotArgs& args);

// The --q option of commands that take one configuration.
void add_q_option(CLI::App& cmd, std::string& text);
// Parses --q for `model` (actuated order): exactly nq finite values.
Eigen::VectorXd parse_q(const Model& model, const std::string& text);

// "v1,v2,...": exactly `expected` finite numbers; InputError naming `option` otherwise.
std::vector<double> parse_vector(const std::string& text, std::size_t expected, const std::string& option);

// Short decimal for tables; JSON gets full precision from nlohmann.
std::string fmt(double value, int precision = 6);

using Command = std::function<int()>;

// Progress on stderr: a bar redrawn in place on a terminal, one line per 10%
// otherwise (logs, CI). One instance per stage name.
class ProgressReporter {
 public:
  void operator()(const std::string& stage, std::size_t done, std::size_t total);

 private:
  std::string stage_;
  int last_decile_ = -1;
  bool tty_ = false, checked_ = false;
};

}  // namespace hycol::cli
