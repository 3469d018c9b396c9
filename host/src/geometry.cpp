#include "hycol/geometry.hpp"

namespace hycol {
namespace {
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;
}  // namespace

const char* shape_kind(const Shape& shape) {
  return std::visit(Overloaded{[](const Box&) { return "box"; }, [](const Cylinder&) { return "cylinder"; },
                               [](const Sphere&) { return "sphere"; }, [](const Mesh&) { return "mesh"; }},
                    shape);
}

std::size_t triangle_count(const Shape& shape) {
  if (const auto* mesh = std::get_if<Mesh>(&shape)) return mesh->data ? mesh->data->triangles.size() : 0;
  return 0;
}

Eigen::AlignedBox3d bounds(const Shape& shape, const Eigen::Isometry3d& placement) {
  Eigen::AlignedBox3d box;
  const Eigen::Matrix3d& r = placement.linear();
  const Eigen::Vector3d& t = placement.translation();
  std::visit(Overloaded{
                 [&](const Box& b) {
                   const Eigen::Vector3d half = r.cwiseAbs() * (0.5 * b.size);
                   box.extend(t - half);
                   box.extend(t + half);
                 },
                 [&](const Cylinder& c) {
                   // Extent of a disc of radius r with normal z along each world axis.
                   const Eigen::Vector3d axis = r.col(2);
                   Eigen::Vector3d half;
                   for (int i = 0; i < 3; ++i)
                     half[i] = 0.5 * c.length * std::abs(axis[i]) + c.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
                   box.extend(t - half);
                   box.extend(t + half);
                 },
                 [&](const Sphere& s) {
                   box.extend(t - Eigen::Vector3d::Constant(s.radius));
                   box.extend(t + Eigen::Vector3d::Constant(s.radius));
                 },
                 [&](const Mesh& m) {
                   if (!m.data) return;
                   for (const auto& v : m.data->vertices) box.extend(placement * v);
                 }},
             shape);
  return box;
}

}  // namespace hycol
