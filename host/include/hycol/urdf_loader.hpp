// URDF (through urdfdom) to hycol::Model.
#pragma once

#include <string>
#include <vector>

#include "hycol/model.hpp"
#include "hycol/resource_resolver.hpp"

namespace hycol {

struct UrdfOptions {
  // Actuated joint order. Empty: URDF document order.
  std::vector<std::string> joint_order;
  // Where joint_order came from, for error messages ("robot.yaml:12").
  std::string joint_order_origin;
};

// Reads the URDF file and its meshes. Throws InputError (one line, naming the
// file) for malformed XML, unsupported joints (mimic, planar), missing meshes,
// unknown packages and a joint_order that is not a permutation of the
// actuated joints. Sampling ranges default to the joint limits where finite,
// else [-pi, pi]; the robot config may override them afterwards.
Model load_urdf(const std::string& urdf_path, const ResourceResolver& resolver, const UrdfOptions& options = {});

// Fills Model::moves from the tree; load_urdf calls it.
void compute_support(Model& model);

}  // namespace hycol
