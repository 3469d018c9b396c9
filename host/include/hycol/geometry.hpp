// Collision geometry of a link, as read from the robot description.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace hycol {

struct Box {
  Eigen::Vector3d size;  // full edge lengths, centred on the element frame
};

struct Cylinder {
  double radius;
  double length;  // along the element's z axis, centred
};

struct Sphere {
  double radius;
};

// A triangle soup in the element frame with the URDF `scale` already applied.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

struct Mesh {
  std::string uri;        // as written in the URDF
  std::string path;       // resolved file
  Eigen::Vector3d scale;  // as written in the URDF
  std::shared_ptr<const TriangleMesh> data;
};

using Shape = std::variant<Box, Cylinder, Sphere, Mesh>;

const char* shape_kind(const Shape& shape);

// Number of triangles of a mesh shape, 0 for primitives.
std::size_t triangle_count(const Shape& shape);

// Axis-aligned bounds of the shape placed at `placement` (exact for meshes and
// boxes, tight for spheres and cylinders).
Eigen::AlignedBox3d bounds(const Shape& shape, const Eigen::Isometry3d& placement);

// One <collision> element of a link.
struct CollisionElement {
  int link = -1;                     // index into Model::links
  std::string name;                  // URDF name attribute, or LINK/N
  Eigen::Isometry3d origin;          // element frame in the link frame
  Shape shape;
};

}  // namespace hycol
