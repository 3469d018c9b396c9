// Least-volume capsules containing a body's collision geometry.
//
// Algorithm (fit_capsule):
//
// 1. Reduction. The distance to a segment is a convex function of the point,
//    so over the convex hull of a set of centres its maximum is reached at a
//    hull vertex; balls of one radius therefore only matter through the hull
//    vertices of their centres. Balls are grouped by radius (mesh vertices and
//    box corners: 0; each sphere; each cylinder's rim samples) and each group
//    is reduced to its qhull vertices (all of it when qhull cannot build a 3-D
//    hull, e.g. a flat group). Solo-12's bodies go from 1500-2700 distinct
//    mesh vertices to 360-490 hull vertices.
// 2. Start: principal-axis capsule. Axis = eigenvector of the largest
//    eigenvalue of the covariance of the reduced centres, through their mean;
//    the segment is first the span of their projections, then shrunk to the
//    least-volume segment on that line (alternating golden-section searches on
//    the two ends; the radius is a convex function of the two ends).
// 3. NLopt LD_SLSQP on the constrained form: 7 variables (a, b, r), minimise
//    pi r^2 |b - a| + 4/3 pi r^3 subject to one smooth constraint per reduced
//    ball, dist(c_i, [a, b]) + r_i <= r, with analytic gradients. Why this
//    and not a derivative-free method on the 6 endpoint coordinates with r
//    eliminated (r(a, b) = max of the reaches): that objective has a kink
//    wherever the farthest ball changes, and the optimum sits on such kinks
//    (several balls touch the capsule); Subplex and Nelder-Mead stall there.
//    Measured on Solo-12 and hookquad, Subplex alone ended up to 6% above the
//    optimum and gave different capsules for mirror-image legs, while SLSQP
//    from the principal-axis start matched the best of 200 random starts on
//    every body (to 6 digits) and gives mirror-image capsules. SLSQP's
//    constraint tolerance does not matter for containment: only its a and b
//    are kept, the radius is recomputed (step 5).
// 4. Polish: LN_SBPLX on the eliminated form (every point contains the
//    geometry) from the best of {start, SLSQP}, restarted with a smaller step
//    until a restart gains less than 1e-9; the result is therefore never
//    worse than the start, even if SLSQP fails. Deterministic: no random
//    start; SLSQP, Subplex, qhull (no 'QR') and the reductions are.
// 5. Final check over ALL balls (not only the hull vertices): with the
//    radius that contains the reduced set, the excess over every ball above
//    options.tolerance means the reduction was wrong: RuntimeFailure. The
//    returned radius is then recomputed exactly over every ball, so the
//    capsule contains every ball (excess <= 0, with the same arithmetic as
//    containment_excess).
//
// hull_volume: qhull volume of the convex hull of the balls, each ball of
// radius > 0 replaced by kSphereSamples points of a spherical Fibonacci
// lattice on its surface (a sampled inner approximation: 0.56% low for a lone
// sphere; exact for meshes and boxes).
#include "hycol/det_math.hpp"
#include "hycol/capsule_fit.hpp"
#include "hycol/capsule_cover.hpp"

#include <libqhull_r/libqhull_r.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlopt.hpp>
#include <variant>

#include "hycol/error.hpp"

namespace hycol {
namespace {

constexpr int kRimSamples = 64;      // per cylinder rim
constexpr int kSphereSamples = 1024;  // per ball, for hull_volume only

// Parameter t in [0, 1] of the point of segment [a, b] nearest to p.
double nearest_parameter(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double denom = ab.squaredNorm();
  return std::clamp(denom > 0 ? (p - a).dot(ab) / denom : 0.0, 0.0, 1.0);
}

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (p - (a + nearest_parameter(p, a, b) * (b - a))).norm();
}

// How far the ball reaches from the segment. Shared by the fit and by
// containment_excess so that the final radius and the excess agree to the bit.
double reach(const BodyPoint& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return segment_distance(q.p, a, b) + q.radius;
}

double max_reach(const std::vector<BodyPoint>& points, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double r = 0;
  for (const BodyPoint& q : points) r = std::max(r, reach(q, a, b));
  return r;
}

double volume_of(double radius, double length) {
  return M_PI * radius * radius * length + 4.0 / 3.0 * M_PI * radius * radius * radius;
}

// qhull in 3-D. Returns false when qhull fails (fewer than 4 points, flat or
// otherwise degenerate input); `vertices` gets the indices of the hull
// vertices, in increasing order.
bool convex_hull(const std::vector<Eigen::Vector3d>& points, std::vector<int>* vertices, double* volume) {
  if (points.size() < 4) return false;
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  std::FILE* sink = std::fopen("/dev/null", "w");
  if (sink == nullptr) sink = std::tmpfile();
  if (sink == nullptr) throw RuntimeFailure("capsule fit: cannot open a sink for qhull messages");
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, sink);
  char command[] = "qhull Qt FA";
  const int code =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command, nullptr, sink);
  const bool ok = code == qh_ERRnone;
  if (ok) {
    if (vertices) {
      vertices->clear();
      vertexT* vertex;
      FORALLvertices vertices->push_back(qh_pointid(qh, vertex->point));
      std::sort(vertices->begin(), vertices->end());
    }
    if (volume) *volume = qh->totvol;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(sink);
  return ok;
}

// The balls that can be the farthest from some segment (see step 1).
std::vector<BodyPoint> reduce(const std::vector<BodyPoint>& points) {
  std::map<double, std::vector<Eigen::Vector3d>> groups;
  for (const BodyPoint& q : points) groups[q.radius].push_back(q.p);
  std::vector<BodyPoint> out;
  for (const auto& [radius, centres] : groups) {
    std::vector<int> keep;
    if (convex_hull(centres, &keep, nullptr)) {
      for (int i : keep) out.push_back({centres[static_cast<std::size_t>(i)], radius});
    } else {
      for (const auto& c : centres) out.push_back({c, radius});
    }
  }
  return out;
}

double hull_volume_of(const std::vector<BodyPoint>& reduced) {
  double max_radius = 0;
  for (const BodyPoint& q : reduced) max_radius = std::max(max_radius, q.radius);
  std::vector<Eigen::Vector3d> samples;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (const BodyPoint& q : reduced) {
    if (q.radius <= 0) {
      samples.push_back(q.p);
      continue;
    }
    // Fewer samples on small balls (cylinder rim samples): the error of an
    // inscribed polyhedron scales with the ball's area over the sample count.
    const double share = q.radius / max_radius;
    const int n = std::max(16, static_cast<int>(std::ceil(kSphereSamples * share * share)));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / n;
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = golden * i;
      samples.push_back(q.p + q.radius * Eigen::Vector3d(rho * det::cos(phi), rho * det::sin(phi), z));
    }
  }
  double volume = 0;
  return convex_hull(samples, nullptr, &volume) ? volume : 0.0;
}

// Minimises g on [lo, hi] (golden section; g unimodal or close to it).
template <class G>
double golden_section(G&& g, double lo, double hi, int iterations = 60) {
  const double k = (std::sqrt(5.0) - 1.0) / 2.0;
  const double lo0 = lo, hi0 = hi;
  double x1 = hi - k * (hi - lo), x2 = lo + k * (hi - lo);
  double g1 = g(x1), g2 = g(x2);
  for (int i = 0; i < iterations; ++i) {
    if (g1 <= g2) {
      hi = x2;
      x2 = x1;
      g2 = g1;
      x1 = hi - k * (hi - lo);
      g1 = g(x1);
    } else {
      lo = x1;
      x1 = x2;
      g1 = g2;
      x2 = lo + k * (hi - lo);
      g2 = g(x2);
    }
  }
  // The ends themselves are candidates too (a zero-length capsule, a full span).
  double best = g1 <= g2 ? x1 : x2, g_best = std::min(g1, g2);
  for (double end : {lo0, hi0}) {
    const double g_end = g(end);
    if (g_end < g_best) {
      best = end;
      g_best = g_end;
    }
  }
  return best;
}

Capsule<double> principal_axis(const std::vector<BodyPoint>& reduced) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const BodyPoint& q : reduced) mean += q.p;
  mean /= static_cast<double>(reduced.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const BodyPoint& q : reduced) cov += (q.p - mean) * (q.p - mean).transpose();
  if (!(cov.norm() > 0)) return {mean, mean, max_reach(reduced, mean, mean)};
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d u = eig.eigenvectors().col(2).normalized();

  // On the line mean + s u: ball i at axial s_i, radial rho_i.
  std::vector<double> s(reduced.size()), rho(reduced.size());
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (std::size_t i = 0; i < reduced.size(); ++i) {
    const Eigen::Vector3d d = reduced[i].p - mean;
    s[i] = d.dot(u);
    rho[i] = (d - s[i] * u).norm();
    smin = std::min(smin, s[i]);
    smax = std::max(smax, s[i]);
  }
  auto radius = [&](double s0, double s1) {
    double r = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double over = std::max({s0 - s[i], 0.0, s[i] - s1});
      r = std::max(r, std::hypot(rho[i], over) + reduced[i].radius);
    }
    return r;
  };
  auto volume = [&](double s0, double s1) { return volume_of(radius(s0, s1), s1 - s0); };
  double s0 = smin, s1 = smax;
  for (int round = 0; round < 6; ++round) {
    s0 = golden_section([&](double x) { return volume(x, s1); }, smin, s1);
    s1 = golden_section([&](double x) { return volume(s0, x); }, s0, smax);
  }
  const Eigen::Vector3d a = mean + s0 * u, b = mean + s1 * u;
  return {a, b, max_reach(reduced, a, b)};
}

// Lengths are normalised for the optimisers (centre of the bounding box at
// the origin, size ~1), so that tolerances and steps do not depend on units.
struct Normalised {
  Eigen::Vector3d centre;
  double scale;
  std::vector<BodyPoint> balls;

  explicit Normalised(const std::vector<BodyPoint>& reduced) {
    Eigen::AlignedBox3d box;
    double max_radius = 0;
    for (const BodyPoint& q : reduced) {
      box.extend(q.p);
      max_radius = std::max(max_radius, q.radius);
    }
    centre = box.center();
    scale = std::max(box.diagonal().norm() + 2 * max_radius, 1e-9);
    for (const BodyPoint& q : reduced) balls.push_back({(q.p - centre) / scale, q.radius / scale});
  }
  std::vector<double> to_x(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const Eigen::Vector3d na = (a - centre) / scale, nb = (b - centre) / scale;
    return {na.x(), na.y(), na.z(), nb.x(), nb.y(), nb.z()};
  }
  Eigen::Vector3d point(const std::vector<double>& x, int end) const {
    const auto i = static_cast<std::size_t>(3 * end);
    return centre + scale * Eigen::Vector3d(x[i], x[i + 1], x[i + 2]);
  }
};

// The volume as a function of the two ends, radius eliminated (the least
// radius that contains every ball): every point is a containing capsule.
// Remembers the best point it was evaluated at, whoever evaluates it.
struct EliminatedVolume {
  explicit EliminatedVolume(const std::vector<BodyPoint>& b) : balls(&b) {}
  const std::vector<BodyPoint>* balls;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  unsigned evaluations = 0;

  double operator()(const std::vector<double>& x) {
    ++evaluations;
    const Eigen::Vector3d a(x[0], x[1], x[2]), b(x[3], x[4], x[5]);
    const double v = volume_of(max_reach(*balls, a, b), (b - a).norm());
    if (v < best) {
      best = v;
      best_x.assign(x.begin(), x.begin() + 6);
    }
    return v;
  }
  static double call(const std::vector<double>& x, std::vector<double>& /*grad*/, void* self) {
    return (*static_cast<EliminatedVolume*>(self))(x);
  }
};

// The smooth constrained form for SLSQP: x = (a, b, r), minimise the volume
// subject to dist(c_i, [a, b]) + r_i - r <= 0 for every ball. The gradient of
// the distance to a segment is, by the envelope theorem, (1 - t) n for a and
// t n for b, with t the parameter of the nearest point and n the unit vector
// from the ball centre to it. |b - a| is smoothed at 0 by `delta` (1e-7 of the
// body size) so that zero-length capsules (spheres) are reachable.
struct ConstrainedVolume {
  const std::vector<BodyPoint>* balls;
  double delta = 1e-7;

  static double objective(unsigned /*n*/, const double* x, double* grad, void* self_) {
    const auto* self = static_cast<const ConstrainedVolume*>(self_);
    const Eigen::Vector3d d = Eigen::Vector3d(x[3], x[4], x[5]) - Eigen::Vector3d(x[0], x[1], x[2]);
    const double r = x[6];
    const double smooth = std::sqrt(d.squaredNorm() + self->delta * self->delta);
    const double length = smooth - self->delta;
    if (grad) {
      const Eigen::Vector3d dl = d / smooth;
      for (int i = 0; i < 3; ++i) {
        grad[i] = -M_PI * r * r * dl[i];
        grad[3 + i] = M_PI * r * r * dl[i];
      }
      grad[6] = 2 * M_PI * r * length + 4 * M_PI * r * r;
    }
    return volume_of(r, length);
  }

  static void constraints(unsigned m, double* result, unsigned /*n*/, const double* x, double* grad, void* self_) {
    const auto* self = static_cast<const ConstrainedVolume*>(self_);
    const Eigen::Vector3d a(x[0], x[1], x[2]), b(x[3], x[4], x[5]);
    for (unsigned i = 0; i < m; ++i) {
      const BodyPoint& q = (*self->balls)[i];
      const double t = nearest_parameter(q.p, a, b);
      const Eigen::Vector3d diff = (a + t * (b - a)) - q.p;
      const double dist = diff.norm();
      result[i] = dist + q.radius - x[6];
      if (grad) {
        double* g = grad + 7 * static_cast<std::size_t>(i);
        const Eigen::Vector3d n = dist > 0 ? Eigen::Vector3d(diff / dist) : Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) {
          g[k] = (1 - t) * n[k];
          g[3 + k] = t * n[k];
        }
        g[6] = -1;
      }
    }
  }
};

// NLopt reports "cannot improve further" (roundoff_limited, NLOPT_FAILURE such
// as SLSQP's iteration limit) as std::runtime_error; those leave a usable
// iterate, which is only ever a candidate. invalid_argument is a bug here.
template <class F>
void run_nlopt(F&& optimise) {
  try {
    optimise();
  } catch (const std::invalid_argument& e) {
    throw RuntimeFailure(std::string("capsule fit: NLopt rejected the problem: ") + e.what());
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

std::vector<BodyPoint> body_points(const Model& model, const Body& body) {
  std::vector<BodyPoint> out;
  for (std::size_t i = 0; i < body.elements.size(); ++i) {
    const CollisionElement& element = model.collision[static_cast<std::size_t>(body.elements[i])];
    const Eigen::Isometry3d& placement = body.element_placement[i];
    if (const auto* mesh = std::get_if<Mesh>(&element.shape)) {
      if (!mesh->data) continue;
      std::vector<Eigen::Vector3d> v = mesh->data->vertices;
      auto less = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
        return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
      };
      std::sort(v.begin(), v.end(), less);
      v.erase(std::unique(v.begin(), v.end()), v.end());
      for (const auto& p : v) out.push_back({placement * p, 0.0});
    } else if (const auto* box = std::get_if<Box>(&element.shape)) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * box->size.x(), (c & 2 ? 0.5 : -0.5) * box->size.y(),
                                     (c & 4 ? 0.5 : -0.5) * box->size.z());
        out.push_back({placement * corner, 0.0});
      }
    } else if (const auto* sphere = std::get_if<Sphere>(&element.shape)) {
      out.push_back({placement.translation(), sphere->radius});
    } else if (const auto* cylinder = std::get_if<Cylinder>(&element.shape)) {
      // The capsule, convex, contains both rims and hence the cylinder.
      for (double z : {-0.5 * cylinder->length, 0.5 * cylinder->length}) add_cylinder_rim(*cylinder, placement, z, out);
    }
  }
  return out;
}

void add_cylinder_rim(const Cylinder& cylinder, const Eigen::Isometry3d& placement, double z,
                      std::vector<BodyPoint>& out) {
  // Two consecutive samples s1, s2 of a rim: the arc between them lies within
  // the sagitta R (1 - cos(pi/K)) of the chord [s1, s2], so balls of that
  // radius on the samples have a convex hull containing the arc.
  const double gap = cylinder.radius * (1.0 - det::cos(M_PI / kRimSamples));
  for (int k = 0; k < kRimSamples; ++k) {
    const double t = 2.0 * M_PI * k / kRimSamples;
    const Eigen::Vector3d p(cylinder.radius * det::cos(t), cylinder.radius * det::sin(t), z);
    out.push_back({placement * p, gap});
  }
}

double containment_excess(const Capsule<double>& capsule, const std::vector<BodyPoint>& points) {
  double excess = -std::numeric_limits<double>::infinity();
  for (const BodyPoint& q : points) excess = std::max(excess, reach(q, capsule.a, capsule.b) - capsule.radius);
  return excess;
}

double capsule_volume(const Capsule<double>& capsule) {
  return volume_of(capsule.radius, (capsule.b - capsule.a).norm());
}

Capsule<double> principal_axis_capsule(const std::vector<BodyPoint>& points) {
  if (points.empty()) throw RuntimeFailure("capsule fit: no geometry");
  Capsule<double> c = principal_axis(reduce(points));
  c.radius = max_reach(points, c.a, c.b);
  return c;
}

CapsuleFit fit_capsule(const std::vector<BodyPoint>& points, const CapsuleFitOptions& options) {
  if (points.empty()) throw RuntimeFailure("capsule fit: no geometry");
  const std::vector<BodyPoint> reduced = reduce(points);
  const Capsule<double> start = principal_axis(reduced);
  const Normalised problem(reduced);
  EliminatedVolume volume(problem.balls);
  std::vector<double> x = problem.to_x(start.a, start.b);
  volume(x);  // the start is a candidate: the result is never worse

  // 1. SLSQP on the constrained form, from the principal-axis start.
  const unsigned slsqp_budget = std::max(1u, options.max_evaluations / 2);
  {
    ConstrainedVolume constrained{&problem.balls};
    nlopt::opt opt(nlopt::LD_SLSQP, 7);
    opt.set_min_objective(&ConstrainedVolume::objective, &constrained);
    opt.add_inequality_mconstraint(&ConstrainedVolume::constraints, &constrained,
                                   std::vector<double>(problem.balls.size(), 1e-12));
    opt.set_xtol_rel(1e-12);
    opt.set_ftol_rel(1e-14);
    opt.set_maxeval(static_cast<int>(slsqp_budget));
    std::vector<double> y = x;
    y.push_back(start.radius / problem.scale);
    double f = 0;
    run_nlopt([&] { opt.optimize(y, f); });
    if (std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); })) volume(y);
  }

  // 2. Subplex polish of the best point on the eliminated form, restarted
  //    with a smaller step until a restart gains less than 1e-9.
  x = volume.best_x;
  double step = 0.02, previous = volume.best;
  for (int restart = 0; restart < 8 && volume.evaluations < options.max_evaluations; ++restart) {
    nlopt::opt opt(nlopt::LN_SBPLX, 6);
    opt.set_min_objective(&EliminatedVolume::call, &volume);
    opt.set_initial_step(step);
    opt.set_xtol_abs(1e-12);
    opt.set_ftol_rel(1e-13);
    opt.set_maxeval(static_cast<int>(options.max_evaluations - volume.evaluations));
    double f = 0;
    run_nlopt([&] { opt.optimize(x, f); });
    x = volume.best_x;
    if (!(previous - volume.best > 1e-9 * volume.best)) break;
    previous = volume.best;
    step *= 0.3;
  }

  // 3. Back to body coordinates; the end nearer the body frame origin (the
  //    joint) is `a` (ties: the lexicographically smaller).
  Eigen::Vector3d a = problem.point(x, 0), b = problem.point(x, 1);
  const double na = a.norm(), nb = b.norm();
  if (nb < na - 1e-12 * problem.scale ||
      (std::abs(nb - na) <= 1e-12 * problem.scale &&
       std::lexicographical_compare(b.data(), b.data() + 3, a.data(), a.data() + 3)))
    std::swap(a, b);

  // 4. The optimisers saw the hull vertices only: check every ball.
  CapsuleFit fit;
  fit.capsule = {a, b, max_reach(reduced, a, b)};
  const double missed = containment_excess(fit.capsule, points);
  if (missed > options.tolerance) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "capsule fit: the fitted capsule misses the geometry by %.3g m (tolerance %.3g m)", missed,
                  options.tolerance);
    throw RuntimeFailure(buffer);
  }
  fit.capsule.radius = max_reach(points, a, b);  // exact over every ball: excess <= 0
  fit.excess = containment_excess(fit.capsule, points);
  fit.volume = capsule_volume(fit.capsule);
  fit.hull_volume = hull_volume_of(reduced);
  return fit;
}

std::vector<Capsule<double>> fit_alternative(const CapsuleFit& fit, std::size_t k) {
  if (k == 0) return {fit.capsule};
  return fit.covers.at(k - 1);
}

RobotCapsules robot_capsules(const Robot& robot, const RobotCapsuleOptions& robot_options) {
  const CapsuleFitOptions& options = robot_options.fit;
  RobotCapsules out;
  out.bodies = collision_bodies(robot.model);
  for (const auto& [link, pinned] : robot.config.capsules) {
    const int l = robot.model.link_index(link);
    if (body_of_link(out.bodies, l) < 0)
      throw InputError(robot.config.path + ":" + std::to_string(pinned.line) + ": capsules." + link +
                       ": the link has no collision geometry");
  }
  for (const Body& body : out.bodies) {
    const std::string& name = robot.model.links[static_cast<std::size_t>(body.link)].name;
    const std::vector<BodyPoint> points = body_points(robot.model, body);
    const auto it = robot.config.capsules.find(name);
    if (it == robot.config.capsules.end()) {
      CapsuleFit fit = fit_capsule(points, options);
      if (fit.hull_volume > 0 && fit.volume > robot_options.loose_ratio * fit.hull_volume) {
        CapsuleCoverOptions cover_options;
        cover_options.max_edge = robot_options.cover_max_edge;
        cover_options.fit = options;
        const std::vector<BodyPiece> pieces = body_pieces(robot.model, body, robot_options.cover_max_edge);
        for (std::size_t count = 2; count <= robot_options.max_cover; ++count)
          fit.covers.push_back(fit_capsule_cover(pieces, count, cover_options).capsules);
      }
      out.fits.push_back(std::move(fit));
      continue;
    }
    CapsuleFit fit;
    fit.capsule = it->second.capsule;
    fit.pinned = true;
    fit.excess = containment_excess(fit.capsule, points);
    if (fit.excess > options.tolerance) {
      char excess[32];
      std::snprintf(excess, sizeof excess, "%.3g", fit.excess);
      throw InputError(robot.config.path + ":" + std::to_string(it->second.line) + ": capsules." + name +
                       ": does not contain the geometry (excess " + excess + " m)");
    }
    fit.volume = capsule_volume(fit.capsule);
    fit.hull_volume = hull_volume_of(reduce(points));
    out.fits.push_back(fit);
  }
  return out;
}

}  // namespace hycol
