// Collision bodies: links merged over fixed joints.
//
// A link attached by a fixed joint never moves relative to its parent, so for
// self-collision it is part of the parent: Solo-12's FL_FOOT belongs to the body
// FL_LOWER_LEG (the paper's lower-leg capsule covers the foot). A body is named
// after its root link (the root of the tree, or a link whose parent joint is
// actuated); pairs, capsules and, later, firmware tables are per body.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hycol/model.hpp"

namespace hycol {

struct Body {
  int link = -1;                  // the body's root link, whose frame is the body frame
  std::vector<int> links;         // every link in the body, root first
  std::vector<int> elements;      // collision elements of those links
  std::vector<Eigen::Isometry3d> element_placement;  // per element: element frame in the body frame
};

// Bodies in link order; only those with at least one collision element.
std::vector<Body> collision_bodies(const Model& model);

// The body whose links contain `link`, or -1.
int body_of_link(const std::vector<Body>& bodies, int link);

}  // namespace hycol
