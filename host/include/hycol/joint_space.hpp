// The joint subspace of one body pair (#4): the actuated joints between the
// two bodies (q_R), their sampling ranges, which of them are angles that wrap
// around, and the reference configuration that holds every other joint.
//
// The pair's collision test (FCL collide on the real geometry) as a function
// of q_R alone is the ground truth of everything learned from it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hycol/bodies.hpp"
#include "hycol/robot_config.hpp"

namespace hycol {

struct JointSpaceProblem {
  std::string robot;                      // config name
  std::string pair;                       // "A|B", as in `hycol pairs`
  std::vector<Body> bodies;               // every collision body of the robot
  int body_a = -1, body_b = -1;           // indices into bodies, name order
  std::vector<int> joints;                // q indices of q_R, ascending
  std::vector<std::string> joint_names;
  Eigen::VectorXd lower, upper;           // sampling range per joint of q_R
  std::vector<bool> periodic;             // full-turn angles: d_S is measured around the circle
  Eigen::VectorXd reference;              // full configuration, nq values

  int dimension() const { return static_cast<int>(joints.size()); }
  const Body& a() const { return bodies[static_cast<std::size_t>(body_a)]; }
  const Body& b() const { return bodies[static_cast<std::size_t>(body_b)]; }
};

// The pair "A|B" (either order) of `robot`. The reference configuration is 0
// for every joint, clamped into its sampling range. Any pair can be asked for
// (triage only recommends); throws InputError when a name is not a collision
// body or the pair has no joint or more than 4 joints between its bodies.
JointSpaceProblem joint_space_problem(const Robot& robot, const std::string& pair);

using LabelProgress = std::function<void(std::size_t done, std::size_t total)>;

// FCL collide on the pair, as a function of q_R: 1 colliding, 0 free, per
// column of q (n_R x M). The FCL geometry is built once; calls run over
// `threads` (0: every core) and, each column being independent, give the same
// labels for any thread count. One call at a time per labeller.
class CollisionLabeler {
 public:
  CollisionLabeler(const Robot& robot, const JointSpaceProblem& problem, unsigned threads = 0);
  ~CollisionLabeler();
  std::vector<std::uint8_t> operator()(const Eigen::MatrixXd& q, const LabelProgress& progress = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace hycol
