// FCL view of a Model's collision geometry.
//
// CollisionModel holds the FCL geometries (BVH of OBBRSS for meshes, FCL
// primitives otherwise), built once and shared between threads. CollisionData
// holds the per-thread FCL objects whose placements follow a kinematics Data.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "hycol/kinematics.hpp"
#include "hycol/model.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
template <typename S>
class CollisionObject;
}  // namespace fcl

namespace hycol {

class CollisionModel {
 public:
  explicit CollisionModel(const Model& model);
  const Model& model() const { return *model_; }
  // One per Model::collision element.
  const std::vector<std::shared_ptr<fcl::CollisionGeometry<double>>>& geometries() const { return geometries_; }

 private:
  const Model* model_;
  std::vector<std::shared_ptr<fcl::CollisionGeometry<double>>> geometries_;
};

// One per thread. Safe to construct while other threads use the same
// CollisionModel: the model's geometries compute their local bounding box once
// (FCL's CollisionObject constructor would otherwise rewrite it).
class CollisionData {
 public:
  explicit CollisionData(const CollisionModel& cmodel);
  ~CollisionData();
  CollisionData(CollisionData&&) noexcept;
  CollisionData& operator=(CollisionData&&) noexcept;

  // Places every collision object from the link placements in `data`.
  void update(const Data& data);
  fcl::CollisionObject<double>& object(std::size_t element) { return *objects_[element]; }

 private:
  const CollisionModel* cmodel_;
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> objects_;
};

struct PairDistance {
  // Minimum over the element pairs of the two links. FCL reports 0 (meshes)
  // or a negative penetration (primitives) when they intersect; for
  // primitives both points are then the deepest contact point.
  double distance;
  Eigen::Vector3d point_a;  // nearest point on link a, world frame
  Eigen::Vector3d point_b;  // nearest point on link b, world frame
  int element_a;            // the elements that realise the minimum
  int element_b;
};

// Element-level forms: the minimum / any over every pair (element of `a`,
// element of `b`). The link forms below use each link's own elements; pair
// triage uses bodies (links merged over fixed joints, bodies.hpp).
bool collide_elements(CollisionData& cdata, const std::vector<int>& elements_a, const std::vector<int>& elements_b);
PairDistance distance_elements(CollisionData& cdata, const std::vector<int>& elements_a,
                               const std::vector<int>& elements_b);

// Whether any collision element of link a intersects one of link b, at the
// placements of the last CollisionData::update.
bool collide(const CollisionModel& cmodel, CollisionData& cdata, int link_a, int link_b);

// Distance with nearest points between links a and b. Throws RuntimeFailure
// when one of them has no collision geometry.
PairDistance distance(const CollisionModel& cmodel, CollisionData& cdata, int link_a, int link_b);

}  // namespace hycol
