#include "hycol/collision_scene.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/AABB.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <map>

#include "hycol/error.hpp"

namespace hycol {
namespace {

// FCL's CollisionObject constructor calls computeLocalAABB() on its geometry,
// which rewrites (through intermediate values) a bounding box that every
// CollisionData of the model shares and reads in update(). These geometries
// compute it once, in CollisionModel's constructor, and ignore later calls, so
// a CollisionData can be built while other threads use the model.
template <class Geometry>
class LocalAabbOnce final : public Geometry {
 public:
  using Geometry::Geometry;
  void computeLocalAABB() override {
    if (computed_) return;
    Geometry::computeLocalAABB();
    computed_ = true;
  }

 private:
  bool computed_ = false;  // written only while the CollisionModel is built
};

std::shared_ptr<fcl::CollisionGeometryd> make_bvh(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<LocalAabbOnce<fcl::BVHModel<fcl::OBBRSSd>>>();
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  bvh->addSubModel(points, triangles);
  bvh->endModel();
  return bvh;
}

}  // namespace

CollisionModel::CollisionModel(const Model& model) : model_(&model) {
  // Elements sharing one mesh (same file and scale) share one BVH.
  std::map<const TriangleMesh*, std::shared_ptr<fcl::CollisionGeometryd>> bvhs;
  for (const CollisionElement& element : model.collision) {
    std::shared_ptr<fcl::CollisionGeometryd> g;
    if (const auto* box = std::get_if<Box>(&element.shape)) {
      g = std::make_shared<LocalAabbOnce<fcl::Boxd>>(box->size);
    } else if (const auto* cyl = std::get_if<Cylinder>(&element.shape)) {
      g = std::make_shared<LocalAabbOnce<fcl::Cylinderd>>(cyl->radius, cyl->length);
    } else if (const auto* sphere = std::get_if<Sphere>(&element.shape)) {
      g = std::make_shared<LocalAabbOnce<fcl::Sphered>>(sphere->radius);
    } else {
      const Mesh& mesh = std::get<Mesh>(element.shape);
      auto& cached = bvhs[mesh.data.get()];
      if (!cached) cached = make_bvh(*mesh.data);
      g = cached;
    }
    g->computeLocalAABB();  // the one real computation (shared BVHs: the first)
    geometries_.push_back(std::move(g));
  }
}

CollisionData::CollisionData(const CollisionModel& cmodel) : cmodel_(&cmodel) {
  for (const auto& g : cmodel.geometries()) objects_.push_back(std::make_unique<fcl::CollisionObjectd>(g));
}
CollisionData::~CollisionData() = default;
CollisionData::CollisionData(CollisionData&&) noexcept = default;
CollisionData& CollisionData::operator=(CollisionData&&) noexcept = default;

void CollisionData::update(const Data& data) {
  const Model& model = cmodel_->model();
  for (std::size_t e = 0; e < objects_.size(); ++e) {
    const CollisionElement& element = model.collision[e];
    objects_[e]->setTransform(data.link_placement[static_cast<std::size_t>(element.link)] * element.origin);
    objects_[e]->computeAABB();
  }
}

bool collide_elements(CollisionData& cdata, const std::vector<int>& elements_a, const std::vector<int>& elements_b) {
  const fcl::CollisionRequestd request;  // one contact is enough for a yes/no
  for (int ea : elements_a) {
    for (int eb : elements_b) {
      fcl::CollisionResultd result;
      fcl::collide(&cdata.object(static_cast<std::size_t>(ea)), &cdata.object(static_cast<std::size_t>(eb)), request,
                   result);
      if (result.isCollision()) return true;
    }
  }
  return false;
}

bool collide(const CollisionModel& cmodel, CollisionData& cdata, int link_a, int link_b) {
  const Model& model = cmodel.model();
  return collide_elements(cdata, model.links[static_cast<std::size_t>(link_a)].collision,
                          model.links[static_cast<std::size_t>(link_b)].collision);
}

PairDistance distance(const CollisionModel& cmodel, CollisionData& cdata, int link_a, int link_b) {
  const Model& model = cmodel.model();
  const auto& ca = model.links[static_cast<std::size_t>(link_a)].collision;
  const auto& cb = model.links[static_cast<std::size_t>(link_b)].collision;
  if (ca.empty() || cb.empty())
    throw RuntimeFailure("distance: link '" + model.links[static_cast<std::size_t>(ca.empty() ? link_a : link_b)].name +
                         "' has no collision geometry");
  return distance_elements(cdata, ca, cb);
}

PairDistance distance_elements(CollisionData& cdata, const std::vector<int>& ca, const std::vector<int>& cb) {
  PairDistance best{std::numeric_limits<double>::infinity(), {}, {}, -1, -1};
  // Unsigned distance: FCL 0.7 solves sphere-sphere, sphere-box and
  // sphere-cylinder exactly on that path, and returns -1 for penetrating
  // primitives (0 for meshes). Its signed path is libccd GJK/EPA for every
  // primitive pair: nearest points off by ~1e-4 m, and touching shapes trip an
  // assertion that Debian's libfcl keeps (abort) or loop. Penetration depth is
  // therefore taken from collide() contacts, as FCL itself does for meshes.
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  fcl::CollisionRequestd contact_request(8, true);
  for (int ea : ca) {
    for (int eb : cb) {
      const auto* oa = &cdata.object(static_cast<std::size_t>(ea));
      const auto* ob = &cdata.object(static_cast<std::size_t>(eb));
      fcl::DistanceResultd result;
      fcl::distance(oa, ob, request, result);
      PairDistance pair{result.min_distance, result.nearest_points[0], result.nearest_points[1], ea, eb};
      if (pair.distance < 0) {
        fcl::CollisionResultd contacts;
        fcl::collide(oa, ob, contact_request, contacts);
        double deepest = 0;
        bool found = false;
        for (std::size_t i = 0; i < contacts.numContacts(); ++i) {
          const fcl::Contactd& c = contacts.getContact(i);
          if (!found || c.penetration_depth > deepest) {
            found = true;
            deepest = std::max(0.0, c.penetration_depth);
            pair.point_a = pair.point_b = c.pos;
          }
        }
        if (!found) {
          // Touching within FCL's tolerances: distance 0, in the middle of the
          // overlap of the bounding boxes.
          fcl::AABBd overlap;
          oa->getAABB().overlap(ob->getAABB(), overlap);
          pair.point_a = pair.point_b = overlap.center();
        }
        pair.distance = -deepest;
      }
      if (pair.distance < best.distance) best = pair;
    }
  }
  return best;
}

}  // namespace hycol
