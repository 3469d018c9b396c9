#include "hycol/model.hpp"
#include <algorithm>

namespace hycol {

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Fixed: return "fixed";
  }
  return "?";
}

int Model::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int Model::joint_index(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

std::vector<int> joints_between(const Model& m, int a, int b) {
  auto chain = [&](int link) {
    std::vector<int> links;
    for (int l = link; l >= 0;) {
      links.push_back(l);
      const int pj = m.links[static_cast<std::size_t>(l)].parent_joint;
      l = pj < 0 ? -1 : m.joints[static_cast<std::size_t>(pj)].parent_link;
    }
    return links;  // link ... root
  };
  const std::vector<int> ca = chain(a), cb = chain(b);
  std::vector<int> joints;
  auto climb = [&](const std::vector<int>& c, const std::vector<int>& other) {
    for (int l : c) {
      if (std::find(other.begin(), other.end(), l) != other.end()) break;  // common ancestor
      const Joint& j = m.joints[static_cast<std::size_t>(m.links[static_cast<std::size_t>(l)].parent_joint)];
      if (j.actuated()) joints.push_back(j.q_index);
    }
  };
  climb(ca, cb);
  climb(cb, ca);
  std::sort(joints.begin(), joints.end());
  return joints;
}

}  // namespace hycol
