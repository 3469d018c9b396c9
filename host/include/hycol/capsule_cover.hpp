// Several capsules for one body: a cover for a body that one capsule fits
// loosely (Solo-12's flat, cross-shaped base: one capsule of radius 109 mm
// around a body 50 mm thick).
//
// A union of capsules is not convex, so containing the vertices is not
// enough: the body is cut into convex pieces (mesh triangles split until no
// edge is longer than `max_edge`, boxes and cylinders into cells of at most
// that size, spheres whole), and every piece is contained whole in one
// capsule of the cover. Every point of the geometry is then inside the cover,
// so the cover's distance to another body's capsules is a lower bound of the
// mesh distance, as for one capsule.
//
// A mesh piece covers the mesh's surface (FCL's mesh collision is between
// triangles); a primitive's pieces cover its solid.
#pragma once

#include <cstddef>
#include <vector>

#include "hycol/capsule.hpp"
#include "hycol/capsule_fit.hpp"

namespace hycol {

// A convex piece of a body: the convex hull of its balls.
struct BodyPiece {
  std::vector<BodyPoint> balls;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mean of the ball centres
};

std::vector<BodyPiece> body_pieces(const Model& model, const Body& body, double max_edge);

struct CapsuleCoverOptions {
  double max_edge = 0.01;       // m: longest edge of a piece
  unsigned iterations = 12;     // reassignment rounds per start
  CapsuleFitOptions fit;
};

struct CapsuleCover {
  std::vector<Capsule<double>> capsules;
  double volume = 0;            // sum of the capsules' volumes (m^3), the fit's objective
};

// A cover of `count` capsules (count >= 1) whose summed volume is the least
// this search finds. Starts: the pieces cut into `count` slabs of equal width
// along principal axes (every way of writing count as a product over the
// three axes); each start is improved by rounds of "each piece to the capsule
// that needs to grow least for it, then each capsule refitted to its pieces"
// (fit_capsule: least volume). Deterministic. Throws RuntimeFailure when the
// result does not contain every piece (cover_excess > tolerance).
CapsuleCover fit_capsule_cover(const std::vector<BodyPiece>& pieces, std::size_t count,
                               const CapsuleCoverOptions& options = {});

// max over the pieces of (the least containment_excess of the piece over the
// cover's capsules); <= 0 means every piece is inside some capsule.
double cover_excess(const std::vector<Capsule<double>>& cover, const std::vector<BodyPiece>& pieces);

}  // namespace hycol
