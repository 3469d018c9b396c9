// hycol fk ROBOT --q v1,...,vn [--frame NAME]... [--jacobian] [--json]
// hycol fk ROBOT --trajectory FILE.csv [--columns PREFIX] [--time COLUMN] [--frame NAME]... [-o FILE]
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hycol/atomic_file.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/validation.hpp"  // read_joint_table

namespace hycol::cli {
namespace {

// --trajectory: a CSV row of frame origins (m, root frame) per input row, the
// input's key column first (its cells as written) or the row number.
std::string frame_paths(const Model& m, const std::vector<int>& frames, const JointTable& table) {
  std::string out = table.key_name.empty() ? "row" : table.key_name;
  for (int l : frames) {
    const std::string& name = m.links[static_cast<std::size_t>(l)].name;
    out += "," + name + "_x," + name + "_y," + name + "_z";
  }
  out += "\n";
  Data data(m);
  char cell[48];
  for (std::size_t r = 0; r < table.q.size(); ++r) {
    forward_kinematics(m, data, Eigen::Map<const Eigen::VectorXd>(table.q[r].data(), m.nq()));
    out += table.key_name.empty() ? std::to_string(r + 1) : table.keys[r];
    for (int l : frames) {
      const Eigen::Vector3d p = data.link_placement[static_cast<std::size_t>(l)].translation();
      std::snprintf(cell, sizeof cell, ",%.6f,%.6f,%.6f", p.x(), p.y(), p.z());
      out += cell;
    }
    out += "\n";
  }
  return out;
}

}  // namespace

Command register_fk(CLI::App& app) {
  auto* cmd = app.add_subcommand("fk", "Link frame placements (and Jacobians) at a joint configuration");
  struct Args {
    RobotArgs robot;
    std::string q, trajectory, columns = "q_", time = "t_us", output;
    std::vector<std::string> frames;
    bool jacobian = false;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  auto* q_option = cmd->add_option("--q", args->q, "Joint positions in the actuated order (rad, m), comma-separated")
                       ->type_name("v1,...,vn");
  auto* trajectory = cmd->add_option("--trajectory", args->trajectory,
                                     "Instead of --q, every row of a CSV with a header (as hycol-motorsim --csv and "
                                     "hycol-pilot --csv write): a CSV of the frames' origins per row, "
                                     "TIME,LINK_x,LINK_y,LINK_z,... (m, root frame)")
                         ->type_name("FILE.csv")
                         ->excludes(q_option);
  auto* columns = cmd->add_option("--columns", args->columns,
                                  "With --trajectory: the joint columns are PREFIX<joint> (default q_; hycol-pilot's "
                                  "reference: q_ref_)")
                      ->type_name("PREFIX");
  auto* time = cmd->add_option("--time", args->time,
                               "With --trajectory: the column copied as the output's first (default t_us; without "
                               "it in the file, the row number, 'row')")
                   ->type_name("COLUMN");
  auto* output = cmd->add_option("-o,--output", args->output, "With --trajectory: write the CSV to FILE (default stdout)")
                     ->type_name("FILE");
  cmd->add_option("--frame", args->frames, "Link frame to report (repeatable; default: every link)")
      ->type_name("NAME");
  cmd->add_flag("--jacobian", args->jacobian, "Also report the 6 x n frame Jacobian (linear rows first, world frame)")
      ->excludes(trajectory);
  cmd->add_flag("--json", args->json, "Write JSON to stdout")->excludes(trajectory);
  return [args, q_option, columns, time, output]() {
    if (args->trajectory.empty()) {
      if (q_option->count() == 0) throw InputError("--q or --trajectory is required");
      for (const CLI::Option* o : {columns, time, output})
        if (o->count() > 0) throw InputError(o->get_name() + " needs --trajectory");
    }
    if (!args->trajectory.empty() && args->columns.empty()) throw InputError("--columns: an empty prefix");
    const Robot robot = load(args->robot);
    const Model& m = robot.model;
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
    if (!args->trajectory.empty()) {
      std::vector<std::string> joints;
      for (int i = 0; i < m.nq(); ++i) joints.push_back(m.actuated_joint(i).name);
      const JointTable table = read_joint_table(args->trajectory, joints, args->columns, args->time, time->count() > 0);
      const std::string csv = frame_paths(m, frames, table);
      if (args->output.empty())
        std::fwrite(csv.data(), 1, csv.size(), stdout);
      else
        write_file_atomically(args->output, csv);
      return 0;
    }
    const Eigen::VectorXd q = parse_q(m, args->q);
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
