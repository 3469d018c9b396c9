// Conservative capsules for collision bodies: least-volume capsule containing
// every point of the body's collision geometry.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hycol/bodies.hpp"
#include "hycol/capsule.hpp"
#include "hycol/robot_config.hpp"

namespace hycol {

// A ball in the body frame. The union of a body's balls covers its geometry:
// mesh vertices and box corners are balls of radius 0 (the capsule is convex,
// so containing them contains their hull), a sphere is its own ball, a
// cylinder's rims are sampled with balls that close the gaps between samples.
struct BodyPoint {
  Eigen::Vector3d p;
  double radius = 0;
};

std::vector<BodyPoint> body_points(const Model& model, const Body& body);

// The balls of a cylinder's rim at height z along its axis, placed in the body
// frame (body_points samples both rims; a cover's pieces, the rims of each slice).
void add_cylinder_rim(const Cylinder& cylinder, const Eigen::Isometry3d& placement, double z,
                      std::vector<BodyPoint>& out);

// max over the balls of (distance of the centre to the segment + ball radius - capsule radius);
// <= 0 means the capsule contains the geometry.
double containment_excess(const Capsule<double>& capsule, const std::vector<BodyPoint>& points);

double capsule_volume(const Capsule<double>& capsule);

struct CapsuleFitOptions {
  double tolerance = 1e-9;        // containment slack allowed after fitting (m)
  unsigned max_evaluations = 20000;
};

// Covers of several capsules (capsule_cover.hpp) are fitted for a body whose
// capsule is loose: capsule volume above `loose_ratio` times its hull's.
struct RobotCapsuleOptions {
  CapsuleFitOptions fit;
  double loose_ratio = 3.5;
  std::size_t max_cover = 4;      // capsules in the largest cover tried
  double cover_max_edge = 0.01;   // m: pieces of the covers (capsule_cover.hpp)
};

struct CapsuleFit {
  Capsule<double> capsule;
  bool pinned = false;            // taken from the robot config, not fitted
  double volume = 0;              // capsule volume (m^3)
  double hull_volume = 0;         // convex hull volume of the body's geometry (m^3)
  double excess = 0;              // containment_excess of the capsule (<= 0 when it contains)
  // Loose, unpinned bodies only: covers[i] has i + 2 capsules (each contains
  // every piece of the body in one of its capsules). The triage chooses.
  std::vector<std::vector<Capsule<double>>> covers;
};

// Least-volume capsule containing `points` (NLopt, from a principal-axis
// start). Throws RuntimeFailure when the result does not contain every point
// (beyond options.tolerance). By convention `a` is the end nearer the body
// frame origin.
CapsuleFit fit_capsule(const std::vector<BodyPoint>& points, const CapsuleFitOptions& options = {});

// The start of fit_capsule: the axis is the principal axis of the points, the
// segment the least-volume one on that line, the radius the smallest that
// contains every point. fit_capsule's volume is never above this one's.
Capsule<double> principal_axis_capsule(const std::vector<BodyPoint>& points);

struct RobotCapsules {
  std::vector<Body> bodies;
  std::vector<CapsuleFit> fits;   // per body, same order
};

// Fitted for every body, or taken from the config's `capsules` where pinned
// (a pinned capsule that does not contain its geometry is an InputError naming
// the config line, since it would not be conservative).
RobotCapsules robot_capsules(const Robot& robot, const RobotCapsuleOptions& options = {});

// The capsules of alternative `k` of a fit: 0 is the one capsule, k >= 1 is covers[k - 1].
std::vector<Capsule<double>> fit_alternative(const CapsuleFit& fit, std::size_t k);

}  // namespace hycol
