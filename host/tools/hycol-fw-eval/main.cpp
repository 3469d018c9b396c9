// hycol-fw-eval: evaluates a generated model with the firmware library itself
// (C, float or fixed point) on joint positions read as CSV from stdin.
//
//   in:  one line per configuration: n joint positions (rad, actuated order),
//        optionally followed by n velocities (rad/s); blank lines and lines
//        starting with '#' are skipped.
//   out: a header "PAIR,...,tau_0,...,tau_{n-1}", then per input line each
//        pair's safety distance (m for capsule pairs, rad for joint-space
//        pairs: d̂ - d_off; <= 0 means collision predicted) and the saturated
//        safety torques (N·m).
// Exit codes: 0 ok, 1 the model's tables fail their check, 2 bad input.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "fw_models.hpp"

namespace {

const char* error_name(int32_t code) {
  switch (code) {
    case HYCOL_OK: return "HYCOL_OK";
    case HYCOL_ERROR_ARGUMENT: return "HYCOL_ERROR_ARGUMENT";
    case HYCOL_ERROR_MODEL: return "HYCOL_ERROR_MODEL";
    case HYCOL_ERROR_CHECKSUM: return "HYCOL_ERROR_CHECKSUM";
    case HYCOL_ERROR_INPUT: return "HYCOL_ERROR_INPUT";
    case HYCOL_ERROR_NUMERIC: return "HYCOL_ERROR_NUMERIC";
    default: return "unknown error";
  }
}

struct BadInput {
  std::string message;
};

std::vector<double> parse_line(const std::string& line, std::size_t number) {
  std::vector<double> values;
  std::size_t at = 0;
  while (at <= line.size()) {
    std::size_t comma = line.find(',', at);
    if (comma == std::string::npos) comma = line.size();
    const std::string field = line.substr(at, comma - at);
    const char* begin = field.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    while (end != nullptr && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
    if (end == begin || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(value))
      throw BadInput{"stdin:" + std::to_string(number) + ": field " + std::to_string(values.size() + 1) + " '" +
                     field + "' is not a finite number"};
    values.push_back(value);
    at = comma + 1;
  }
  return values;
}

int32_t to_fixed(double value, int frac, double limit, const char* what, std::size_t index, std::size_t number) {
  const double scaled = std::nearbyint(std::ldexp(value, frac));
  if (!(std::fabs(value) <= limit) || scaled >= 2147483647.0 || scaled <= -2147483648.0)
    throw BadInput{"stdin:" + std::to_string(number) + ": " + what + "_" + std::to_string(index) + " = " +
                   std::to_string(value) + " is outside the fixed-point range"};
  return static_cast<int32_t>(scaled);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluate a generated hycol model with the firmware library (CSV on stdin, CSV on stdout)"};
  std::string model_name = "hookquad";
  bool fixed = false, list = false;
  app.add_option("--model", model_name, "Generated model (folder name in generated/)");
  app.add_flag("--fixed", fixed, "Use the fixed-point tables and library (default: float)");
  app.add_flag("--list", list, "List the generated models linked in, and exit");
  CLI11_PARSE(app, argc, argv);

  if (list) {
    for (std::size_t i = 0; i < hycol::fw::kGeneratedModelCount; ++i) {
      const auto& m = hycol::fw::kGeneratedModels[i];
      std::printf("%s %s %s %u joints %u pairs\n", m.name, m.info->generator_version, m.info->content_hash,
                  m.float_tables->joint_count,
                  unsigned(m.float_tables->capsule_pair_count + m.float_tables->joint_space_pair_count));
    }
    return 0;
  }
  const hycol::fw::GeneratedModel* model = hycol::fw::find_generated_model(model_name);
  if (model == nullptr) {
    std::string names;
    for (std::size_t i = 0; i < hycol::fw::kGeneratedModelCount; ++i)
      names += std::string(i ? ", " : "") + hycol::fw::kGeneratedModels[i].name;
    std::fprintf(stderr, "hycol-fw-eval: --model %s: no such generated model (have: %s)\n", model_name.c_str(),
                 names.c_str());
    return 2;
  }
  const int32_t check = fixed ? hycol_model_q_check(model->fixed_tables) : hycol_model_f32_check(model->float_tables);
  if (check != HYCOL_OK) {
    std::fprintf(stderr, "hycol-fw-eval: model %s (%s): the tables fail their check: %s\n", model_name.c_str(),
                 fixed ? "fixed point" : "float", error_name(check));
    return 1;
  }
  const hycol_model_f32& tables = *model->float_tables;
  const std::size_t n = tables.joint_count;
  const std::size_t pairs = std::size_t(tables.capsule_pair_count) + tables.joint_space_pair_count;

  std::string header;
  for (std::size_t i = 0; i < pairs; ++i) header += std::string(tables.pair_names[i]) + ",";
  for (std::size_t j = 0; j < n; ++j) header += "tau_" + std::to_string(j) + (j + 1 < n ? "," : "\n");
  std::fputs(header.c_str(), stdout);

  static hycol_data_f32 data_f32;
  static hycol_data_q data_q;
  hycol_data_f32_init(&data_f32);
  hycol_data_q_init(&data_q);
  std::string line;
  std::size_t number = 0;
  try {
    while (std::getline(std::cin, line)) {
      ++number;
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const std::vector<double> values = parse_line(line, number);
      if (values.size() != n && values.size() != 2 * n)
        throw BadInput{"stdin:" + std::to_string(number) + ": expected " + std::to_string(n) + " positions or " +
                       std::to_string(2 * n) + " positions and velocities, got " + std::to_string(values.size()) +
                       " values"};
      const bool has_v = values.size() == 2 * n;
      std::vector<double> distance(pairs), tau(n);
      int32_t rc;
      if (fixed) {
        std::vector<int32_t> q(n), v(n);
        for (std::size_t j = 0; j < n; ++j) {
          q[j] = to_fixed(values[j], HYCOL_Q_ANGLE_FRAC, HYCOL_MAX_ABS_Q, "q", j, number);
          if (has_v) v[j] = to_fixed(values[n + j], HYCOL_Q_VELOCITY_FRAC, HYCOL_MAX_ABS_V, "v", j, number);
        }
        rc = hycol_evaluate_q(model->fixed_tables, &data_q, q.data(), has_v ? v.data() : nullptr);
        for (std::size_t i = 0; i < pairs; ++i) distance[i] = std::ldexp(double(data_q.distance[i]), -HYCOL_Q_DISTANCE_FRAC);
        for (std::size_t j = 0; j < n; ++j) tau[j] = std::ldexp(double(data_q.tau[j]), -HYCOL_Q_TORQUE_FRAC);
      } else {
        std::vector<float> q(n), v(n);
        for (std::size_t j = 0; j < n; ++j) {
          q[j] = float(values[j]);
          if (has_v) v[j] = float(values[n + j]);
        }
        rc = hycol_evaluate_f32(model->float_tables, &data_f32, q.data(), has_v ? v.data() : nullptr);
        for (std::size_t i = 0; i < pairs; ++i) distance[i] = data_f32.distance[i];
        for (std::size_t j = 0; j < n; ++j) tau[j] = data_f32.tau[j];
      }
      if (rc != HYCOL_OK)
        throw BadInput{"stdin:" + std::to_string(number) + ": the firmware rejected the input: " + error_name(rc)};
      std::string out;
      char buffer[32];
      for (std::size_t i = 0; i < pairs; ++i) {
        std::snprintf(buffer, sizeof buffer, "%.9g,", distance[i]);
        out += buffer;
      }
      for (std::size_t j = 0; j < n; ++j) {
        std::snprintf(buffer, sizeof buffer, j + 1 < n ? "%.9g," : "%.9g\n", tau[j]);
        out += buffer;
      }
      std::fputs(out.c_str(), stdout);
    }
  } catch (const BadInput& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "hycol-fw-eval: %s\n", e.message.c_str());
    return 2;
  }
  return 0;
}
