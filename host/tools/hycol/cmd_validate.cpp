// hycol validate ROBOT: the generated model (the firmware library on the
// tables hycol generate writes) against FCL on the meshes (#9,
// docs/validate.md). Exit 0 when no collision is missed, 3 when one is
// (the examples say where), 2 for bad input, 1 for other failures.
#include <algorithm>
#include <chrono>
#include <optional>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "cli_common.hpp"
#include "hycol/error.hpp"
#include "hycol/validation.hpp"

namespace hycol::cli {
namespace {

// The CRC-32 the generated <name>_info.c states for a path.
std::uint32_t stated_crc(const std::string& dir, const std::string& name, FirmwarePath path) {
  const std::string file = dir + "/" + name + "_info.c";
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot read (--tables: the folder hycol generate wrote)");
  std::stringstream text;
  text << in.rdbuf();
  const std::string key = path == FirmwarePath::Float ? "crc32_f32" : "crc32_q";
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, std::regex("\\." + key + " = (0x[0-9A-Fa-f]{8})")))
    throw InputError(file + ": no ." + key + " field");
  return static_cast<std::uint32_t>(std::stoul(m[1].str(), nullptr, 16));
}

}  // namespace

Command register_validate(CLI::App& app) {
  auto* cmd = app.add_subcommand("validate",
                                 "The generated model (firmware library, generated tables) against FCL on the meshes: "
                                 "missed collisions and the lost range, whole robot and per pair");
  struct Args {
    RobotArgs robot;
    std::string models, pairs, tables, trajectory, tracking;
    std::uint64_t samples = 100000, seed = 1;
    unsigned threads = 0;
    bool json = false, fixed = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  cmd->add_option("--samples", args->samples, "Configurations, uniform in the sampling ranges (default 100000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  cmd->add_option("--seed", args->seed, "Seed of the configurations (default 1)");
  cmd->add_option("--threads", args->threads, "Threads (default: every core; the counts do not depend on it)");
  cmd->add_flag("--fixed", args->fixed, "The fixed-point path (hycol_model_q) instead of the float one");
  cmd->add_flag("--json", args->json, "Print the result as JSON");
  cmd->add_option("--models", args->models, "Folder of the trained joint-space networks (as hycol generate)");
  cmd->add_option("--pairs", args->pairs, "The triage's pairs file (as hycol generate)");
  cmd->add_option("--tables", args->tables,
                  "A folder hycol generate wrote (e.g. generated/NAME): refuse unless its tables are the ones "
                  "validated (same CRC-32)");
  cmd->add_option("--trajectory", args->trajectory,
                  "Instead of uniform samples, every row of a CSV of joint positions (q_<joint> columns, as "
                  "hycol-motorsim --csv writes): mesh collisions and distances per pair; exit 3 when the meshes "
                  "collide");
  cmd->add_option("--tracking", args->tracking,
                  "With --trajectory: the controller's CSV (hycol-pilot --csv: t_us, state, q_ref_<joint>); also "
                  "report the tracking error where the reference is free (ARMED, no model pair within d0 of it)");
  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    if (!args->tracking.empty() && args->trajectory.empty())
      throw InputError("--tracking " + args->tracking + ": needs --trajectory (the simulated joints to compare with)");
    const Robot robot = load(args->robot);
    const SafetyModelDescription d = describe_safety_model(robot, args->models, args->pairs);
    if (!args->trajectory.empty()) {
      const TrajectoryResult t = check_trajectory(robot, d, read_trajectory_csv(args->trajectory, d.joint_names));
      std::optional<TrackingResult> tracking;
      if (!args->tracking.empty()) tracking = check_tracking(d, args->tracking, args->trajectory);
      if (args->json) {
        nlohmann::json j;
        j["trajectory"] = args->trajectory;
        j["rows"] = t.rows;
        j["colliding_rows"] = t.colliding_rows;
        j["pairs"] = nlohmann::json::array();
        for (const TrajectoryPair& p : t.pairs)
          j["pairs"].push_back({{"name", p.name},
                                {"collisions", p.collisions},
                                {"min_mesh_distance", p.min_mesh_distance},
                                {"min_model_distance", p.min_model_distance}});
        if (tracking)
          j["tracking"] = {{"reference", args->tracking},        {"reference_rows", tracking->reference_rows},
                           {"free_rows", tracking->free_rows},   {"max_error_rad", tracking->max_error},
                           {"rms_error_rad", tracking->rms_error}, {"max_joint", tracking->max_joint},
                           {"max_t_us", tracking->max_time}};
        std::printf("%s\n", j.dump(2).c_str());
      } else {
        std::printf("%s: %llu rows, mesh collisions in %llu\n", args->trajectory.c_str(),
                    static_cast<unsigned long long>(t.rows), static_cast<unsigned long long>(t.colliding_rows));
        std::vector<const TrajectoryPair*> order;
        for (const TrajectoryPair& p : t.pairs) order.push_back(&p);
        std::stable_sort(order.begin(), order.end(), [](const TrajectoryPair* a, const TrajectoryPair* b) {
          return a->min_mesh_distance < b->min_mesh_distance;
        });
        std::printf("  %-32s %10s %16s %17s\n", "pair (closest first)", "collisions", "min mesh dist m",
                    "min model dist");
        for (std::size_t k = 0; k < order.size(); ++k)
          std::printf("  %-32s %10llu %16s %17s\n", order[k]->name.c_str(),
                      static_cast<unsigned long long>(order[k]->collisions), fmt(order[k]->min_mesh_distance, 4).c_str(),
                      fmt(order[k]->min_model_distance, 4).c_str());
        if (tracking)
          std::printf("tracking where the reference is free (ARMED, no model pair within d0 of it): %llu of %llu "
                      "rows, max |q - q_ref| %.4f rad (%s at t_us %s), RMS %.4f rad\n",
                      static_cast<unsigned long long>(tracking->free_rows),
                      static_cast<unsigned long long>(tracking->reference_rows), tracking->max_error,
                      tracking->max_joint.empty() ? "-" : tracking->max_joint.c_str(),
                      tracking->max_time.empty() ? "-" : tracking->max_time.c_str(), tracking->rms_error);
      }
      return t.colliding_rows == 0 ? 0 : 3;
    }
    ValidationOptions options;
    options.samples = args->samples;
    options.seed = args->seed;
    options.threads = args->threads;
    options.path = args->fixed ? FirmwarePath::Fixed : FirmwarePath::Float;
    const std::uint32_t expected = args->tables.empty() ? 0u : stated_crc(args->tables, d.name, options.path);
    ProgressReporter report;
    const ValidationResult r = validate_model(robot, d, options, [&](std::uint64_t done, std::uint64_t total) {
      if (!args->json) report("validate", done, total);
    });
    if (!args->tables.empty() && expected != r.tables_crc32) {
      char buffer[160];
      std::snprintf(buffer, sizeof buffer, "the tables in it have CRC-32 0x%08X, the ones built from %s 0x%08X",
                    static_cast<unsigned>(expected), args->robot.robot.c_str(), static_cast<unsigned>(r.tables_crc32));
      throw InputError(args->tables + ": " + buffer + " (regenerate them, or validate the robot they came from)");
    }
    const char* path = args->fixed ? "fixed" : "float";
    if (args->json) {
      nlohmann::json j;
      j["robot"] = r.robot;
      j["samples"] = r.options.samples;
      j["seed"] = r.options.seed;
      j["path"] = path;
      j["tables_crc32"] = r.tables_crc32;
      j["colliding"] = r.colliding;
      j["free"] = r.free;
      j["missed"] = r.missed;
      j["lost_range_pct"] = r.lost_range_pct;
      j["pairs"] = nlohmann::json::array();
      for (const PairValidation& p : r.pairs) {
        j["pairs"].push_back({{"name", p.name},
                              {"class", p.cls},
                              {"collisions", p.collisions},
                              {"missed", p.missed},
                              {"lost_range_pct", p.lost_range_pct},
                              {"robot_lost_range_pct", p.robot_lost_range_pct},
                              {"sole_robot_lost_range_pct", p.sole_robot_lost_range_pct}});
        if (!p.offset_kind.empty()) j["pairs"].back()["offset"] = p.offset_kind;
      }
      j["missed_examples"] = nlohmann::json::array();
      for (const MissedExample& e : r.missed_examples)
        j["missed_examples"].push_back({{"pair", e.pair}, {"sample", e.sample}, {"q", e.q}});
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%s, %s path (tables CRC-32 0x%08X): %llu configurations (seed %llu) in %.1f s\n", r.robot.c_str(),
                  path, static_cast<unsigned>(r.tables_crc32), static_cast<unsigned long long>(r.options.samples),
                  static_cast<unsigned long long>(r.options.seed), seconds);
      std::printf("  colliding on the meshes: %llu; missed collisions: %llu%s\n",
                  static_cast<unsigned long long>(r.colliding), static_cast<unsigned long long>(r.missed),
                  r.missed == 0 ? "" : "  <- the model let these through");
      std::printf("  whole-robot lost range: %s %% of %llu free configurations flagged\n",
                  fmt(r.lost_range_pct, 3).c_str(), static_cast<unsigned long long>(r.free));
      std::vector<const PairValidation*> order;
      for (const PairValidation& p : r.pairs) order.push_back(&p);
      std::stable_sort(order.begin(), order.end(), [](const PairValidation* a, const PairValidation* b) {
        return a->robot_lost_range_pct > b->robot_lost_range_pct;
      });
      // "own": of the pair's free configurations; "robot": of the whole
      // robot's free ones, flagged by this pair ("alone": by no other).
      std::printf("  %-32s %-12s %10s %8s %9s %9s %9s\n", "pair (most costly first)", "class", "collisions", "missed",
                  "own %", "robot %", "alone %");
      for (const PairValidation* p : order)
        std::printf("  %-32s %-12s %10llu %8llu %9s %9s %9s%s\n", p->name.c_str(), p->cls.c_str(),
                    static_cast<unsigned long long>(p->collisions), static_cast<unsigned long long>(p->missed),
                    fmt(p->lost_range_pct, 3).c_str(), fmt(p->robot_lost_range_pct, 3).c_str(),
                    fmt(p->sole_robot_lost_range_pct, 3).c_str(),
                    p->offset_kind == "empirical" ? "  (empirical offset: not certified)" : "");
      for (const MissedExample& e : r.missed_examples) {
        std::string q;
        for (double v : e.q) q += (q.empty() ? "" : ",") + fmt(v, 6);
        std::printf("  missed: %s at sample %llu, q = %s\n", e.pair.c_str(),
                    static_cast<unsigned long long>(e.sample), q.c_str());
      }
    }
    return r.missed == 0 ? 0 : 3;
  };
}

}  // namespace hycol::cli
