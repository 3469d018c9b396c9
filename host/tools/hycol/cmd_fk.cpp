// hycol fk ROBOT --q v1,...,vn [--frame NAME]... [--jacobian] [--json]
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"

namespace hycol::cli {

Command register_fk(CLI::App& app) {
  auto* cmd = app.add_subcommand("fk", "Link frame placements (and Jacobians) at a joint configuration");
  struct Args {
    RobotArgs robot;
    std::string q;
    std::vector<std::string> frames;
    bool jacobian = false;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  add_q_option(*cmd, args->q);
  cmd->add_option("--frame", args->frames, "Link frame to report (repeatable; default: every link)")
      ->type_name("NAME");
  cmd->add_flag("--jacobian", args->jacobian, "Also report the 6 x n frame Jacobian (linear rows first, world frame)");
  cmd->add_flag("--json", args->json, "Write JSON to stdout");
  return [args]() {
    const Robot robot = load(args->robot);
    const Model& m = robot.model;
    const Eigen::VectorXd q = parse_q(m, args->q);
    std::vector<int> frames;
    if (args->frames.empty()) {
      for (std::size_t l = 0; l < m.links.size(); ++l) frames.push_back(static_cast<int>(l));
    } else {
      for (const std::string& name : args->frames) {
        const int l = m.link_index(name);
        if (l < 0) throw InputError("--frame: unknown link '" + name + "' in " + robot.urdf_path);
        frames.push_back(l);
      }
    }
    Data data(m);
    forward_kinematics(m, data, q);
    Matrix6Xd jac(6, m.nq());
    if (args->json) {
      nlohmann::json out;
      out["joints"] = nlohmann::json::array();
      for (int i = 0; i < m.nq(); ++i) out["joints"].push_back(m.actuated_joint(i).name);
      out["frames"] = nlohmann::json::object();
      for (int l : frames) {
        const Eigen::Isometry3d& x = data.link_placement[static_cast<std::size_t>(l)];
        nlohmann::json f;
        f["translation"] = {x.translation().x(), x.translation().y(), x.translation().z()};
        f["rotation"] = nlohmann::json::array();
        for (int r = 0; r < 3; ++r) f["rotation"].push_back({x.linear()(r, 0), x.linear()(r, 1), x.linear()(r, 2)});
        if (args->jacobian) {
          frame_jacobian(m, data, l, jac);
          f["jacobian"] = nlohmann::json::array();
          for (int r = 0; r < 6; ++r) {
            nlohmann::json row = nlohmann::json::array();
            for (int c = 0; c < m.nq(); ++c) row.push_back(jac(r, c));
            f["jacobian"].push_back(row);
          }
        }
        out["frames"][m.links[static_cast<std::size_t>(l)].name] = f;
      }
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    for (int l : frames) {
      const Eigen::Isometry3d& x = data.link_placement[static_cast<std::size_t>(l)];
      std::printf("%s\n  translation  % .9f % .9f % .9f\n", m.links[static_cast<std::size_t>(l)].name.c_str(),
                  x.translation().x(), x.translation().y(), x.translation().z());
      for (int r = 0; r < 3; ++r)
        std::printf("  %s % .9f % .9f % .9f\n", r == 0 ? "rotation   " : "           ", x.linear()(r, 0),
                    x.linear()(r, 1), x.linear()(r, 2));
      if (args->jacobian) {
        frame_jacobian(m, data, l, jac);
        static const char* const kRows[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
        for (int r = 0; r < 6; ++r) {
          std::printf("  J %s ", kRows[r]);
          for (int c = 0; c < m.nq(); ++c) std::printf(" % .5f", jac(r, c));
          std::printf("\n");
        }
      }
    }
    return 0;
  };
}

}  // namespace hycol::cli
