// hycol collide ROBOT --q v1,...,vn [--pair A:B]... [--top N] [--json]
// FCL collide and distance between link pairs at one configuration.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hycol/collision_scene.hpp"
#include "hycol/error.hpp"

namespace hycol::cli {

Command register_collide(CLI::App& app) {
  auto* cmd = app.add_subcommand("collide", "FCL collision and distance between link pairs at a configuration");
  struct Args {
    RobotArgs robot;
    std::string q;
    std::vector<std::string> pairs;
    int top = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  add_q_option(*cmd, args->q);
  cmd->add_option("--pair", args->pairs,
                  "Link pair A:B to report (repeatable; default: every pair of links with geometry, "
                  "except the config's ignore_pairs)")
      ->type_name("A:B");
  cmd->add_option("--top", args->top, "Report only the N closest pairs (0: all)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "Write JSON to stdout");
  return [args]() {
    const Robot robot = load(args->robot);
    const Model& m = robot.model;
    const Eigen::VectorXd q = parse_q(m, args->q);
    std::vector<std::pair<int, int>> pairs;
    if (args->pairs.empty()) {
      for (std::size_t a = 0; a < m.links.size(); ++a)
        for (std::size_t b = a + 1; b < m.links.size(); ++b) {
          if (m.links[a].collision.empty() || m.links[b].collision.empty()) continue;
          const std::pair<int, int> p{static_cast<int>(a), static_cast<int>(b)};
          if (std::find(robot.ignored_pairs.begin(), robot.ignored_pairs.end(), p) != robot.ignored_pairs.end())
            continue;
          pairs.push_back(p);
        }
    } else {
      for (const std::string& text : args->pairs) {
        const auto colon = text.find(':');
        if (colon == std::string::npos) throw InputError("--pair: expected A:B, got '" + text + "'");
        const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
        const int la = m.link_index(a), lb = m.link_index(b);
        if (la < 0 || lb < 0) throw InputError("--pair: unknown link '" + (la < 0 ? a : b) + "' in " + robot.urdf_path);
        if (la == lb) throw InputError("--pair: '" + text + "' pairs a link with itself");
        for (int l : {la, lb})
          if (m.links[static_cast<std::size_t>(l)].collision.empty())
            throw InputError("--pair: link '" + m.links[static_cast<std::size_t>(l)].name + "' has no collision geometry");
        pairs.emplace_back(la, lb);
      }
    }
    Data data(m);
    forward_kinematics(m, data, q);
    const CollisionModel cmodel(m);
    CollisionData cdata(cmodel);
    cdata.update(data);
    struct Row {
      int a, b;
      bool hit;
      PairDistance d;
    };
    std::vector<Row> rows;
    for (const auto& [a, b] : pairs) rows.push_back({a, b, collide(cmodel, cdata, a, b), distance(cmodel, cdata, a, b)});
    std::stable_sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) {
      if (x.hit != y.hit) return x.hit;
      return x.d.distance < y.d.distance;
    });
    const std::size_t colliding = static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.hit; }));
    if (args->top > 0 && rows.size() > static_cast<std::size_t>(args->top)) rows.resize(static_cast<std::size_t>(args->top));
    auto name = [&](int l) { return m.links[static_cast<std::size_t>(l)].name; };
    if (args->json) {
      nlohmann::json out;
      out["joints"] = nlohmann::json::array();
      for (int i = 0; i < m.nq(); ++i) out["joints"].push_back(m.actuated_joint(i).name);
      out["checked_pairs"] = pairs.size();
      out["colliding_pairs"] = colliding;
      out["pairs"] = nlohmann::json::array();
      for (const Row& r : rows) {
        out["pairs"].push_back({{"a", name(r.a)},
                                {"b", name(r.b)},
                                {"collision", r.hit},
                                {"distance", r.d.distance},
                                {"point_a", {r.d.point_a.x(), r.d.point_a.y(), r.d.point_a.z()}},
                                {"point_b", {r.d.point_b.x(), r.d.point_b.y(), r.d.point_b.z()}},
                                {"element_a", m.collision[static_cast<std::size_t>(r.d.element_a)].name},
                                {"element_b", m.collision[static_cast<std::size_t>(r.d.element_b)].name}});
      }
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    std::printf("%zu pairs checked, %zu in collision%s\n", pairs.size(), colliding,
                args->top > 0 ? (", closest " + std::to_string(rows.size()) + " shown").c_str() : "");
    std::printf("  %-16s %-16s %-9s %10s   %-20s %s\n", "link a", "link b", "collision", "distance", "element a",
                "element b");
    for (const Row& r : rows)
      std::printf("  %-16s %-16s %-9s %10.6f   %-20s %s\n", name(r.a).c_str(), name(r.b).c_str(), r.hit ? "yes" : "no",
                  r.d.distance, m.collision[static_cast<std::size_t>(r.d.element_a)].name.c_str(),
                  m.collision[static_cast<std::size_t>(r.d.element_b)].name.c_str());
    return 0;
  };
}

}  // namespace hycol::cli
