// Mesh files (STL, DAE, OBJ, and whatever else assimp reads) to triangle soups.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "hycol/geometry.hpp"

namespace hycol {

// Loads every triangle of every mesh of the file's scene, with the scene's
// node transforms (DAE units) applied, then `scale`. A DAE <up_axis> is
// ignored, as in RViz: the file's axes are the element frame's axes. Throws
// InputError naming the file when it is missing, unreadable or has no triangle.
std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale);

// Loads each (file, scale) once: Solo-12 uses the same leg mesh on two legs.
class MeshCache {
 public:
  std::shared_ptr<const TriangleMesh> get(const std::string& path, const Eigen::Vector3d& scale);

 private:
  std::map<std::tuple<std::string, double, double, double>, std::shared_ptr<const TriangleMesh>> meshes_;
};

}  // namespace hycol
