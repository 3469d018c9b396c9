#include "hycol/bodies.hpp"

namespace hycol {

std::vector<Body> collision_bodies(const Model& model) {
  // Links come parents first: a link fixed to its parent joins the parent's body.
  std::vector<int> body_root(model.links.size(), -1);
  std::vector<Eigen::Isometry3d> in_root(model.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const int pj = model.links[l].parent_joint;
    if (pj < 0 || model.joints[static_cast<std::size_t>(pj)].actuated()) {
      body_root[l] = static_cast<int>(l);
      continue;
    }
    const Joint& joint = model.joints[static_cast<std::size_t>(pj)];
    const auto parent = static_cast<std::size_t>(joint.parent_link);
    body_root[l] = body_root[parent];
    in_root[l] = in_root[parent] * joint.origin;
  }
  std::vector<Body> bodies;
  std::vector<int> index(model.links.size(), -1);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const auto root = static_cast<std::size_t>(body_root[l]);
    if (index[root] < 0) {
      index[root] = static_cast<int>(bodies.size());
      bodies.push_back({static_cast<int>(root), {}, {}, {}});
    }
    Body& body = bodies[static_cast<std::size_t>(index[root])];
    body.links.push_back(static_cast<int>(l));
    for (int e : model.links[l].collision) {
      body.elements.push_back(e);
      body.element_placement.push_back(in_root[l] * model.collision[static_cast<std::size_t>(e)].origin);
    }
  }
  std::vector<Body> with_geometry;
  for (Body& b : bodies)
    if (!b.elements.empty()) with_geometry.push_back(std::move(b));
  return with_geometry;
}

int body_of_link(const std::vector<Body>& bodies, int link) {
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (int l : bodies[b].links)
      if (l == link) return static_cast<int>(b);
  return -1;
}

}  // namespace hycol
