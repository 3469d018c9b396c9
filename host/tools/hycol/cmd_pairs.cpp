// hycol pairs ROBOT [--samples N] [--seed S] [--threads T] [--json] [--output FILE | --no-write]
// Pair triage: never / always / capsule / joint_space for every body pair.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hycol/atomic_file.hpp"
#include "hycol/error.hpp"
#include "hycol/triage.hpp"

namespace hycol::cli {
namespace {

using nlohmann::json;

json capsule_json(const Capsule<double>& c) {
  return {{"a", {c.a.x(), c.a.y(), c.a.z()}}, {"b", {c.b.x(), c.b.y(), c.b.z()}}, {"radius", c.radius}};
}

// The pairs file: what `--json` prints and what the later stages read.
json to_json(const Robot& robot, const RobotCapsules& capsules, const TriageResult& r) {
  const Model& m = robot.model;
  json out;
  out["robot"] = robot.config.name;
  out["generator"] = std::string("hycol ") + HYCOL_VERSION;
  out["samples"] = r.options.samples;
  out["seed"] = r.options.seed;
  out["options"] = {{"distance_samples", r.options.distance_samples},
                    {"never_margin", r.options.never_margin},
                    {"always_rate", r.options.always_rate},
                    {"close_mean_distance", r.options.close_mean_distance},
                    {"max_joint_space_joints", r.options.max_joint_space_joints},
                    {"capsule_cost_share", r.options.capsule_cost_share},
                    {"cover_gain_share", r.options.cover_gain_share}};
  out["joints"] = json::array();
  for (int q = 0; q < m.nq(); ++q) out["joints"].push_back(m.actuated_joint(q).name);
  out["pairs"] = json::array();
  for (const PairReport& p : r.pairs) {
    json joints = json::array();
    for (int q : p.joints) joints.push_back(m.actuated_joint(q).name);
    out["pairs"].push_back({{"name", p.name},
                            {"class", pair_class_name(p.cls)},
                            {"joints", joints},
                            {"collision_rate", p.collision_rate},
                            {"capsule_false_positive_rate", p.capsule_false_positive_rate},
                            {"capsule_false_negatives", p.capsule_false_negatives},
                            {"mean_distance", p.mean_distance >= 0 ? json(p.mean_distance) : json(nullptr)},
                            {"mean_distance_lower_bound", p.mean_distance_lower_bound},
                            {"min_distance", p.min_distance},
                            {"collisions", p.collisions},
                            {"reason", p.reason}});
    if (p.alternatives.size() > 1) {
      json alternatives = json::array();
      for (const CoverAlternative& a : p.alternatives)
        alternatives.push_back({{"capsules_a", a.capsules_a},
                                {"capsules_b", a.capsules_b},
                                {"false_positive_rate", a.false_positive_rate}});
      out["pairs"].back()["capsule_alternatives"] = alternatives;
    }
  }
  out["disabled"] = json::array();
  for (const DisabledPair& d : r.disabled) out["disabled"].push_back({{"name", d.name}, {"reason", d.reason}});
  json links = json::object();
  for (std::size_t b = 0; b < capsules.bodies.size(); ++b) {
    const CapsuleFit& fit = capsules.fits[b];
    json c = capsule_json(fit.capsule);
    c["pinned"] = fit.pinned;
    // A loose body: the covers tried, and the one the model uses ("cover").
    if (!fit.covers.empty()) {
      const BodyCover& chosen = r.covers[b];
      json alternatives = json::array();
      for (std::size_t k = 0; k < chosen.false_positives.size(); ++k)
        alternatives.push_back({{"capsules", fit_alternative(fit, k).size()},
                                {"false_positives", chosen.false_positives[k]}});
      c["cover_alternatives"] = alternatives;
      if (chosen.cover > 0) {
        json cover = json::array();
        for (const Capsule<double>& k : fit_alternative(fit, chosen.cover)) cover.push_back(capsule_json(k));
        c["cover"] = cover;
      }
    }
    links[m.links[static_cast<std::size_t>(capsules.bodies[b].link)].name] = c;
  }
  out["capsules"] = {{"links", links}};
  return out;
}

void print_table(const TriageResult& r) {
  std::printf("%-28s %-11s %8s %9s %9s %8s  %s\n", "pair", "class", "collide", "mean d", "min d", "caps FP", "reason");
  std::size_t counts[4] = {0, 0, 0, 0};
  for (const PairReport& p : r.pairs) {
    ++counts[static_cast<int>(p.cls)];
    // An exact mean, or ">" its lower bound where the exact one was not needed.
    char mean[32];
    if (p.mean_distance >= 0) std::snprintf(mean, sizeof mean, "%7.2fmm", 1000 * p.mean_distance);
    else std::snprintf(mean, sizeof mean, ">%6.1fmm", 1000 * p.mean_distance_lower_bound);
    std::printf("%-28s %-11s %7.3f%% %9s %7.2fmm %7.2f%%  %s\n", p.name.c_str(), pair_class_name(p.cls),
                100 * p.collision_rate, mean, 1000 * p.min_distance, 100 * p.capsule_false_positive_rate,
                p.reason.c_str());
  }
  for (const DisabledPair& d : r.disabled) std::printf("%-28s %-11s %s\n", d.name.c_str(), "disabled", d.reason.c_str());
  std::printf("\n%zu pairs: %zu capsule, %zu joint_space, %zu never, %zu always; %zu disabled\n", r.pairs.size(),
              counts[static_cast<int>(PairClass::Capsule)], counts[static_cast<int>(PairClass::JointSpace)],
              counts[static_cast<int>(PairClass::Never)], counts[static_cast<int>(PairClass::Always)],
              r.disabled.size());
}

}  // namespace

Command register_pairs(CLI::App& app) {
  auto* cmd = app.add_subcommand("pairs", "Classify body pairs: never, always, capsule or joint_space");
  struct Args {
    RobotArgs robot;
    TriageOptions triage;
    bool json = false;
    std::string output;
    bool no_write = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  cmd->add_option("--samples", args->triage.samples, "Configurations to sample, uniform in the sampling ranges")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", args->triage.seed, "Random seed")->capture_default_str();
  cmd->add_option("--threads", args->triage.threads, "Worker threads (0: every core); results do not depend on it")
      ->capture_default_str();
  cmd->add_option("--distance-samples", args->triage.distance_samples,
                  "Configurations (the first ones) on which exact mesh distances are computed")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Write the result as JSON to stdout instead of a table");
  auto* output = cmd->add_option("--output", args->output,
                                 "Pairs file to write (default: pairs.json beside the robot config)");
  cmd->add_flag("--no-write", args->no_write, "Do not write the pairs file")->excludes(output);
  return [args]() {
    const Robot robot = load(args->robot);
    const RobotCapsules capsules = robot_capsules(robot);
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    int last_decile = -1;
    auto progress = [&](std::uint64_t done, std::uint64_t total) {
      const int decile = static_cast<int>(10 * done / total);
      if (tty) {
        std::fprintf(stderr, "\rtriage: %3d%% (%llu / %llu samples)", static_cast<int>(100 * done / total),
                     static_cast<unsigned long long>(done), static_cast<unsigned long long>(total));
        if (done == total) std::fprintf(stderr, "\n");
      } else if (decile != last_decile) {
        std::fprintf(stderr, "triage: %d%% (%llu / %llu samples)\n", decile * 10,
                     static_cast<unsigned long long>(done), static_cast<unsigned long long>(total));
      }
      last_decile = decile;
    };
    const TriageResult result = triage(robot, capsules, args->triage, progress);
    const json out = to_json(robot, capsules, result);
    std::string path = args->output;
    if (path.empty() && !args->no_write && !robot.config.path.empty())
      path = (std::filesystem::path(robot.config.path).parent_path() / "pairs.json").string();
    if (!path.empty() && !args->no_write) write_file_atomically(path, out.dump(2) + "\n");
    if (args->json) {
      std::cout << out.dump(2) << "\n";
    } else {
      print_table(result);
      if (!path.empty() && !args->no_write) std::printf("wrote %s\n", path.c_str());
    }
    return 0;
  };
}

}  // namespace hycol::cli
