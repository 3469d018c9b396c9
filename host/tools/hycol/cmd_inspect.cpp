// hycol inspect ROBOT [--json]: what the robot model contains.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"

namespace hycol::cli {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json interval(const Interval& i) {
  auto bound = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return json::array({bound(i.lower), bound(i.upper)});
}

json to_json(const Robot& robot) {
  const Model& m = robot.model;
  json out;
  out["robot"] = robot.config.name;
  out["config"] = robot.config.path;
  out["urdf"] = robot.urdf_path;
  out["srdf"] = robot.srdf_path;
  json joints = json::array();
  for (int q = 0; q < m.nq(); ++q) {
    const Joint& j = m.actuated_joint(q);
    joints.push_back({{"name", j.name},
                      {"q_index", q},
                      {"type", joint_type_name(j.type)},
                      {"axis", vec(j.axis)},
                      {"parent", m.links[static_cast<std::size_t>(j.parent_link)].name},
                      {"child", m.links[static_cast<std::size_t>(j.child_link)].name},
                      {"limits", interval(j.limits)},
                      {"velocity_limit", std::isfinite(j.velocity_limit) ? json(j.velocity_limit) : json(nullptr)},
                      {"effort_limit", std::isfinite(j.effort_limit) ? json(j.effort_limit) : json(nullptr)},
                      {"sampling_range", interval(m.sampling_range[static_cast<std::size_t>(q)])}});
  }
  out["joints"] = joints;
  json links = json::array();
  for (const Link& l : m.links) {
    json element_names = json::array();
    for (int e : l.collision) element_names.push_back(m.collision[static_cast<std::size_t>(e)].name);
    links.push_back({{"name", l.name},
                     {"parent_joint", l.parent_joint < 0 ? json(nullptr)
                                                         : json(m.joints[static_cast<std::size_t>(l.parent_joint)].name)},
                     {"collision", element_names}});
  }
  out["links"] = links;
  json elements = json::array();
  std::size_t triangles = 0;
  for (const CollisionElement& e : m.collision) {
    const Eigen::AlignedBox3d box = bounds(e.shape, e.origin);
    json item{{"link", m.links[static_cast<std::size_t>(e.link)].name},
              {"name", e.name},
              {"type", shape_kind(e.shape)},
              {"triangles", triangle_count(e.shape)},
              {"bounding_box", {{"min", vec(box.min())}, {"max", vec(box.max())}}}};
    if (const auto* mesh = std::get_if<Mesh>(&e.shape)) {
      item["file"] = mesh->path;
      item["vertices"] = mesh->data->vertices.size();
      item["scale"] = vec(mesh->scale);
    }
    triangles += triangle_count(e.shape);
    elements.push_back(item);
  }
  out["collision"] = elements;
  json ignored = json::array();
  for (const auto& [a, b] : robot.ignored_pairs)
    ignored.push_back({m.links[static_cast<std::size_t>(a)].name, m.links[static_cast<std::size_t>(b)].name});
  out["ignored_pairs"] = ignored;
  out["counts"] = {{"actuated_joints", m.nq()},
                   {"joints", m.joints.size()},
                   {"links", m.links.size()},
                   {"collision_elements", m.collision.size()},
                   {"triangles", triangles}};
  return out;
}

std::string range_text(const Interval& i) { return "[" + fmt(i.lower, 5) + ", " + fmt(i.upper, 5) + "]"; }

void print_text(const Robot& robot) {
  const Model& m = robot.model;
  std::size_t triangles = 0;
  for (const auto& e : m.collision) triangles += triangle_count(e.shape);
  std::printf("robot %s\n", robot.config.name.c_str());
  if (!robot.config.path.empty()) std::printf("  config  %s\n", robot.config.path.c_str());
  std::printf("  urdf    %s\n", robot.urdf_path.c_str());
  if (!robot.srdf_path.empty()) std::printf("  srdf    %s\n", robot.srdf_path.c_str());
  std::printf("  %d actuated joints, %zu joints, %zu links, %zu collision elements, %zu triangles\n\n", m.nq(),
              m.joints.size(), m.links.size(), m.collision.size(), triangles);
  std::printf("actuated joints (q order)\n");
  std::printf("  %-3s %-22s %-10s %-18s %-20s %s\n", "q", "name", "type", "axis", "limits", "sampling range");
  for (int q = 0; q < m.nq(); ++q) {
    const Joint& j = m.actuated_joint(q);
    const std::string axis = "[" + fmt(j.axis.x(), 3) + " " + fmt(j.axis.y(), 3) + " " + fmt(j.axis.z(), 3) + "]";
    std::printf("  %-3d %-22s %-10s %-18s %-20s %s\n", q, j.name.c_str(), joint_type_name(j.type), axis.c_str(),
                range_text(j.limits).c_str(), range_text(m.sampling_range[static_cast<std::size_t>(q)]).c_str());
  }
  std::printf("\nlinks\n  %-22s %-22s %s\n", "name", "parent joint", "collision elements");
  for (const Link& l : m.links) {
    const std::string parent = l.parent_joint < 0 ? "(root)" : m.joints[static_cast<std::size_t>(l.parent_joint)].name;
    std::printf("  %-22s %-22s %zu\n", l.name.c_str(), parent.c_str(), l.collision.size());
  }
  std::printf("\ncollision elements (bounding box in the link frame, m)\n");
  std::printf("  %-22s %-9s %9s  %-32s %s\n", "link", "type", "triangles", "min", "max");
  for (const CollisionElement& e : m.collision) {
    const Eigen::AlignedBox3d box = bounds(e.shape, e.origin);
    auto v = [](const Eigen::Vector3d& p) {
      return "[" + fmt(p.x(), 4) + ", " + fmt(p.y(), 4) + ", " + fmt(p.z(), 4) + "]";
    };
    std::printf("  %-22s %-9s %9zu  %-32s %s\n", m.links[static_cast<std::size_t>(e.link)].name.c_str(),
                shape_kind(e.shape), triangle_count(e.shape), v(box.min()).c_str(), v(box.max()).c_str());
  }
  if (!robot.ignored_pairs.empty()) {
    std::printf("\nignored pairs (robot config)\n");
    for (const auto& [a, b] : robot.ignored_pairs)
      std::printf("  %s | %s\n", m.links[static_cast<std::size_t>(a)].name.c_str(),
                  m.links[static_cast<std::size_t>(b)].name.c_str());
  }
}

}  // namespace

Command register_inspect(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect", "Show the actuated joints, links and collision geometry of a robot");
  auto args = std::make_shared<RobotArgs>();
  auto json_out = std::make_shared<bool>(false);
  add_robot_args(*cmd, *args);
  cmd->add_flag("--json", *json_out, "Write JSON to stdout instead of a table");
  return [args, json_out]() {
    const Robot robot = load(*args);
    if (*json_out) std::cout << to_json(robot).dump(2) << "\n";
    else print_text(robot);
    return 0;
  };
}

}  // namespace hycol::cli
