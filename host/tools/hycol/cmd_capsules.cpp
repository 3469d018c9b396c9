// hycol capsules ROBOT [--json]: the conservative capsule of every collision
// body (least-volume capsule containing its geometry, or the one pinned in the
// robot config), compared with the config's reference_capsules.
//
// JSON: {"links": {"BODY": {"a": [x, y, z], "b": [x, y, z], "radius": r,
//         "length", "volume", "hull_volume", "volume_ratio" (capsule / hull),
//         "pinned", "excess",
//         "covers" (loose bodies only): [{"capsules": [{"a", "b", "radius"}], "volume"}]}},
//        "reference": {"BODY": {"a", "b", "radius", "volume", "excess",
//         "contains", "radius_difference" (capsule - reference),
//         "a_distance", "b_distance" (ends paired with the nearer reference end),
//         "axis_angle_deg", "volume_ratio" (capsule / reference)}}}
// Lengths in m (the body's root link frame), volumes in m^3.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "hycol/capsule_fit.hpp"

namespace hycol::cli {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Fixed 0.01 mm steps for tables (fits leave 1e-17 residues on symmetric axes).
std::string vec_text(const Eigen::Vector3d& v) {
  char buffer[96];
  auto clean = [](double x) { return std::abs(x) < 5e-6 ? 0.0 : x; };
  std::snprintf(buffer, sizeof buffer, "[%.5f, %.5f, %.5f]", clean(v.x()), clean(v.y()), clean(v.z()));
  return buffer;
}

double length(const Capsule<double>& c) { return (c.b - c.a).norm(); }

// A reference capsule next to the body's capsule.
struct Comparison {
  const RobotConfig::PinnedCapsule* reference = nullptr;
  double volume = 0;
  double excess = 0;             // containment_excess of the reference on the body's geometry
  double radius_difference = 0;  // capsule - reference
  double a_distance = 0, b_distance = 0;
  double axis_angle_deg = kNaN;   // NaN when either capsule has zero length
  double volume_ratio = 0;       // capsule / reference
};

Comparison compare(const Capsule<double>& fitted, const RobotConfig::PinnedCapsule& reference,
                   const std::vector<BodyPoint>& points) {
  const Capsule<double>& ref = reference.capsule;
  Comparison c;
  c.reference = &reference;
  c.volume = capsule_volume(ref);
  c.excess = containment_excess(ref, points);
  c.radius_difference = fitted.radius - ref.radius;
  // Capsules have no orientation: pair the ends the way that matches best.
  const double direct = (fitted.a - ref.a).norm() + (fitted.b - ref.b).norm();
  const double swapped = (fitted.a - ref.b).norm() + (fitted.b - ref.a).norm();
  c.a_distance = direct <= swapped ? (fitted.a - ref.a).norm() : (fitted.a - ref.b).norm();
  c.b_distance = direct <= swapped ? (fitted.b - ref.b).norm() : (fitted.b - ref.a).norm();
  if (length(fitted) > 0 && length(ref) > 0) {
    const double cosine = std::abs((fitted.b - fitted.a).normalized().dot((ref.b - ref.a).normalized()));
    c.axis_angle_deg = std::acos(std::min(1.0, cosine)) * 180.0 / M_PI;
  }
  c.volume_ratio = c.volume > 0 ? capsule_volume(fitted) / c.volume : kNaN;
  return c;
}

struct Report {
  std::vector<std::string> names;
  RobotCapsules capsules;
  std::vector<std::optional<Comparison>> comparisons;  // per body
};

Report build(const Robot& robot) {
  Report r;
  r.capsules = robot_capsules(robot);
  for (std::size_t i = 0; i < r.capsules.bodies.size(); ++i) {
    const Body& body = r.capsules.bodies[i];
    const std::string& name = robot.model.links[static_cast<std::size_t>(body.link)].name;
    r.names.push_back(name);
    const auto it = robot.config.reference_capsules.find(name);
    if (it == robot.config.reference_capsules.end()) {
      r.comparisons.emplace_back();
      continue;
    }
    r.comparisons.push_back(compare(r.capsules.fits[i].capsule, it->second, body_points(robot.model, body)));
  }
  return r;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json to_json(const Report& r) {
  json links = json::object();
  json reference = json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    const CapsuleFit& fit = r.capsules.fits[i];
    links[r.names[i]] = {{"a", vec(fit.capsule.a)},
                         {"b", vec(fit.capsule.b)},
                         {"radius", fit.capsule.radius},
                         {"length", length(fit.capsule)},
                         {"volume", fit.volume},
                         {"hull_volume", fit.hull_volume},
                         {"volume_ratio", number_or_null(fit.hull_volume > 0 ? fit.volume / fit.hull_volume : kNaN)},
                         {"pinned", fit.pinned},
                         {"excess", fit.excess}};
    if (!fit.covers.empty()) {
      json covers = json::array();
      for (const auto& cover : fit.covers) {
        json capsules = json::array();
        double volume = 0;
        for (const Capsule<double>& c : cover) {
          capsules.push_back({{"a", vec(c.a)}, {"b", vec(c.b)}, {"radius", c.radius}});
          volume += capsule_volume(c);
        }
        covers.push_back({{"capsules", capsules}, {"volume", volume}});
      }
      links[r.names[i]]["covers"] = covers;
    }
    if (!r.comparisons[i]) continue;
    const Comparison& c = *r.comparisons[i];
    const Capsule<double>& ref = c.reference->capsule;
    reference[r.names[i]] = {{"a", vec(ref.a)},
                             {"b", vec(ref.b)},
                             {"radius", ref.radius},
                             {"volume", c.volume},
                             {"excess", c.excess},
                             {"contains", c.excess <= CapsuleFitOptions{}.tolerance},
                             {"radius_difference", c.radius_difference},
                             {"a_distance", c.a_distance},
                             {"b_distance", c.b_distance},
                             {"axis_angle_deg", number_or_null(c.axis_angle_deg)},
                             {"volume_ratio", number_or_null(c.volume_ratio)}};
  }
  json out{{"links", links}};
  if (!reference.empty()) out["reference"] = reference;
  return out;
}

void print_text(const Robot& robot, const Report& r) {
  std::printf("robot %s: %zu collision bodies (links merged over fixed joints; frames: the body's root link)\n\n",
              robot.config.name.c_str(), r.names.size());
  std::printf("  %-16s %-30s %-30s %9s %9s %11s %11s %8s %-7s %s\n", "body", "a (m)", "b (m)", "radius", "length",
              "volume m^3", "hull m^3", "cap/hull", "source", "excess (m)");
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    const CapsuleFit& fit = r.capsules.fits[i];
    const std::string ratio = fit.hull_volume > 0 ? fmt(fit.volume / fit.hull_volume, 4) : "-";
    std::printf("  %-16s %-30s %-30s %9s %9s %11s %11s %8s %-7s %s\n", r.names[i].c_str(),
                vec_text(fit.capsule.a).c_str(), vec_text(fit.capsule.b).c_str(), fmt(fit.capsule.radius, 5).c_str(),
                fmt(length(fit.capsule), 5).c_str(), fmt(fit.volume, 4).c_str(), fmt(fit.hull_volume, 4).c_str(),
                ratio.c_str(), fit.pinned ? "pinned" : "fitted", fmt(fit.excess, 3).c_str());
  }
  bool header = false;
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    const CapsuleFit& fit = r.capsules.fits[i];
    if (fit.covers.empty()) continue;
    if (!header) {
      std::printf("\nloose bodies (capsule above %s x its hull): covers of several capsules, each piece of the body in one\n",
                  fmt(RobotCapsuleOptions{}.loose_ratio, 3).c_str());
      header = true;
    }
    for (const auto& cover : fit.covers) {
      double volume = 0;
      for (const Capsule<double>& c : cover) volume += capsule_volume(c);
      std::printf("  %-16s %zu capsules, volume %s m^3 (cover/hull %s)\n", r.names[i].c_str(), cover.size(),
                  fmt(volume, 4).c_str(), fit.hull_volume > 0 ? fmt(volume / fit.hull_volume, 4).c_str() : "-");
      for (const Capsule<double>& c : cover)
        std::printf("  %-16s   a %s b %s radius %s\n", "", vec_text(c.a).c_str(), vec_text(c.b).c_str(),
                    fmt(c.radius, 5).c_str());
    }
  }
  header = false;
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    if (!r.comparisons[i]) continue;
    if (!header) {
      std::printf("\nreference capsules (robot config reference_capsules; differences are capsule - reference)\n");
      header = true;
    }
    const Comparison& c = *r.comparisons[i];
    const Capsule<double>& ref = c.reference->capsule;
    const std::string angle = std::isfinite(c.axis_angle_deg) ? fmt(c.axis_angle_deg, 3) + " deg" : "-";
    std::printf("  %-16s a %s b %s radius %s\n", r.names[i].c_str(), vec_text(ref.a).c_str(), vec_text(ref.b).c_str(),
                fmt(ref.radius, 5).c_str());
    std::printf("  %-16s radius %+.2f mm, ends %.2f mm and %.2f mm apart, axes %s apart, volume capsule/reference %s\n",
                "", 1e3 * c.radius_difference, 1e3 * c.a_distance, 1e3 * c.b_distance, angle.c_str(),
                fmt(c.volume_ratio, 4).c_str());
    if (c.excess <= CapsuleFitOptions{}.tolerance)
      std::printf("  %-16s the reference contains the geometry (excess %s m)\n", "", fmt(c.excess, 3).c_str());
    else
      std::printf("  %-16s the reference does NOT contain the geometry (excess %s m)\n", "", fmt(c.excess, 3).c_str());
  }
}

}  // namespace

Command register_capsules(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "capsules", "Fit the least-volume capsule containing each collision body (or check the pinned ones)");
  auto args = std::make_shared<RobotArgs>();
  auto json_out = std::make_shared<bool>(false);
  add_robot_args(*cmd, *args);
  cmd->add_flag("--json", *json_out, "Write JSON to stdout instead of a table");
  return [args, json_out]() {
    const Robot robot = load(*args);
    const Report report = build(robot);
    if (*json_out) std::cout << to_json(report).dump(2) << "\n";
    else print_text(robot, report);
    return 0;
  };
}

}  // namespace hycol::cli
