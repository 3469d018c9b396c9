#include "cli_common.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "hycol/error.hpp"

namespace hycol::cli {

void add_robot_args(CLI::App& cmd, RobotArgs& args) {
  cmd.add_option("ROBOT", args.robot, "Robot config (host/robots/NAME/robot.yaml) or URDF file")->required();
  cmd.add_option("--package-path", args.package_paths,
                 "NAME=DIR: resolve package://NAME/ URLs in DIR (repeatable; before the config and ROS_PACKAGE_PATH)")
      ->type_name("NAME=DIR");
}

Robot load(const RobotArgs& args) {
  LoadOptions options;
  options.package_paths = args.package_paths;
  return load_robot(args.robot, options);
}

void add_q_option(CLI::App& cmd, std::string& text) {
  cmd.add_option("--q", text, "Joint positions in the actuated order (rad, m), comma-separated")
      ->required()
      ->type_name("v1,...,vn");
}

Eigen::VectorXd parse_q(const Model& model, const std::string& text) {
  const std::vector<double> values = parse_vector(text, static_cast<std::size_t>(model.nq()), "--q");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), model.nq());
}

std::vector<double> parse_vector(const std::string& text, std::size_t expected, const std::string& option) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      while (used < item.size() && item[used] == ' ') ++used;
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      throw InputError(option + ": '" + item + "' is not a finite number");
    }
  }
  if (values.size() != expected)
    throw InputError(option + ": expected " + std::to_string(expected) + " comma-separated values, got " +
                     std::to_string(values.size()));
  return values;
}

std::string fmt(double value, int precision) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
  return buffer;
}

void ProgressReporter::operator()(const std::string& stage, std::size_t done, std::size_t total) {
  if (!checked_) {
    tty_ = ::isatty(STDERR_FILENO) != 0;
    checked_ = true;
  }
  if (stage != stage_) {
    stage_ = stage;
    last_decile_ = -1;
  }
  if (total == 0) return;
  const int percent = static_cast<int>(100 * done / total);
  const int decile = percent / 10;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = kWidth * percent / 100;
    std::fprintf(stderr, "\r%-10s [%s%s] %3d%% (%zu / %zu)", stage.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), percent, done, total);
    if (done == total) std::fprintf(stderr, "\n");
  } else if (decile != last_decile_) {
    std::fprintf(stderr, "%s: %d%% (%zu / %zu)\n", stage.c_str(), decile * 10, done, total);
  }
  last_decile_ = decile;
}

}  // namespace hycol::cli
