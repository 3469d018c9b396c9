#include "hycol/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "hycol/error.hpp"
#include "hycol/urdf_loader.hpp"

namespace fs = std::filesystem;

namespace hycol {
namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
    const YAML::Mark mark = node.Mark();
    const std::string line = mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "";
    throw InputError(path_ + line + ": " + key + ": " + message);
  }

  int line(const YAML::Node& node) const { return node.Mark().line + 1; }

  void expect_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a mapping");
  }

  // Name of a mapping entry: a plain scalar with a value. yaml-cpp marks an
  // empty value where the next token starts, so that is reported at the key.
  std::string key(const std::pair<YAML::Node, YAML::Node>& kv, const std::string& where) const {
    if (!kv.first.IsScalar()) fail(kv.first, where.empty() ? "top level" : where, "expected a name as key");
    const std::string name = kv.first.Scalar();
    if (kv.second.IsNull()) fail(kv.first, where.empty() ? name : where + "." + name, "missing value");
    return name;
  }

  void check_keys(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed) const {
    check_unique(node, where);
    for (const auto& kv : node) {
      const std::string key = this->key(kv, where);
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, where.empty() ? key : where + "." + key, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  void check_unique(const YAML::Node& node, const std::string& where) const {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string name = key(kv, where);
      if (!seen.insert(name).second) fail(kv.first, where.empty() ? name : where + "." + name, "key given twice");
    }
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a string");
    return node.as<std::string>();
  }

  // A number, or pi written as "pi", "-pi", "2*pi", "pi/2", "-3*pi/4".
  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    const std::optional<double> v = parse_config_number(node.Scalar());
    if (!v) fail(node, key, "expected a number or a multiple of pi, got '" + node.Scalar() + "'");
    return *v;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, key, "expected [x, y, z]");
    return {number(node[0], key), number(node[1], key), number(node[2], key)};
  }

  // {LINK: {a: [x, y, z], b: [x, y, z], radius: r}, ...}
  std::map<std::string, RobotConfig::PinnedCapsule> capsules(const YAML::Node& node, const std::string& key) const {
    expect_map(node, key);
    check_unique(node, key);
    std::map<std::string, RobotConfig::PinnedCapsule> out;
    for (const auto& kv : node) {
      const std::string link = this->key(kv, key);
      const std::string at = key + "." + link;
      expect_map(kv.second, at);
      check_keys(kv.second, at, {"a", "b", "radius"});
      for (const char* required : {"a", "b", "radius"})
        if (!kv.second[required]) fail(kv.second, at + "." + required, "required key is missing");
      RobotConfig::PinnedCapsule c;
      c.capsule.a = vector3(kv.second["a"], at + ".a");
      c.capsule.b = vector3(kv.second["b"], at + ".b");
      c.capsule.radius = number(kv.second["radius"], at + ".radius");
      if (!(c.capsule.radius > 0)) fail(kv.second["radius"], at + ".radius", "must be positive");
      c.line = line(kv.first);
      out[link] = c;
    }
    return out;
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (!(v > 0)) fail(node, key, "must be positive");
    return v;
  }

  // certified | empirical
  RobotConfig::Offset offset_kind(const YAML::Node& node, const std::string& key) const {
    const std::string kind = string(node, key);
    if (kind == "certified") return RobotConfig::Offset::Certified;
    if (kind != "empirical") fail(node, key, "expected certified or empirical, got '" + kind + "'");
    return RobotConfig::Offset::Empirical;
  }

  // {d0: x, ke: x, kv: x[, offset: certified|empirical]}, every key optional.
  void gains(const YAML::Node& node, const std::string& key, RobotConfig::SafetyGains& g,
             RobotConfig::Offset* offset) const {
    expect_map(node, key);
    if (offset) check_keys(node, key, {"d0", "ke", "kv", "offset"});
    else check_keys(node, key, {"d0", "ke", "kv"});
    if (node["d0"]) g.d0 = positive(node["d0"], key + ".d0");
    if (node["ke"]) g.ke = positive(node["ke"], key + ".ke");
    if (node["kv"]) g.kv = positive(node["kv"], key + ".kv");
    if (offset && node["offset"]) *offset = offset_kind(node["offset"], key + ".offset");
  }

  // safety: {capsule: {...}, joint_space: {...}, torque_limit: x | {default: x, JOINT: x}}
  RobotConfig::Safety safety(const YAML::Node& node) const {
    RobotConfig::Safety s;
    expect_map(node, "safety");
    check_keys(node, "safety", {"capsule", "joint_space", "torque_limit"});
    s.line = line(node);
    if (node["capsule"]) gains(node["capsule"], "safety.capsule", s.capsule, nullptr);
    if (node["joint_space"]) gains(node["joint_space"], "safety.joint_space", s.joint_space, &s.offset);
    if (const YAML::Node t = node["torque_limit"]) {
      if (t.IsScalar()) {
        s.torque_limit_default = positive(t, "safety.torque_limit");
      } else {
        if (!t.IsMap()) fail(t, "safety.torque_limit", "expected a number (N m) or a mapping of JOINT or default to N m");
        check_unique(t, "safety.torque_limit");
        for (const auto& kv : t) {
          const std::string joint = this->key(kv, "safety.torque_limit");
          const double v = positive(kv.second, "safety.torque_limit." + joint);
          if (joint == "default") {
            s.torque_limit_default = v;
          } else {
            s.torque_limit[joint] = v;
            s.torque_limit_line[joint] = line(kv.first);
          }
        }
      }
    }
    return s;
  }

  Interval interval(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 2) fail(node, key, "expected [lower, upper]");
    Interval r{number(node[0], key), number(node[1], key)};
    if (!(r.lower < r.upper)) fail(node, key, "lower must be below upper");
    return r;
  }

 private:
  std::string path_;
};

}  // namespace

std::optional<double> parse_config_number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  std::string t;
  for (char c : text)
    if (c != ' ') t += c;
  double sign = 1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    sign = t[0] == '-' ? -1 : 1;
    t.erase(0, 1);
  }
  double factor = 1, divisor = 1;
  const auto pi = t.find("pi");
  if (pi != std::string::npos) {
    const std::string before = t.substr(0, pi), after = t.substr(pi + 2);
    bool ok = true;
    auto parse = [&](const std::string& s, double& out) {
      try {
        std::size_t used = 0;
        out = std::stod(s, &used);
        ok = ok && used == s.size() && out > 0;
      } catch (const std::exception&) {
        ok = false;
      }
    };
    if (!before.empty()) {
      if (before.back() != '*') ok = false;
      else parse(before.substr(0, before.size() - 1), factor);
    }
    if (!after.empty()) {
      if (after[0] != '/') ok = false;
      else parse(after.substr(1), divisor);
    }
    if (ok) return sign * factor * M_PI / divisor;
  }
  return std::nullopt;
}

RobotConfig load_robot_config(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": robot config not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  Reader r(path);
  RobotConfig config;
  config.path = path;
  if (!root.IsMap()) throw InputError(path + ": expected a mapping at the top level");
  try {
    r.check_keys(root, "", {"name", "urdf", "srdf", "package_paths", "joints", "sampling_range", "ignore_pairs",
                            "capsules", "reference_capsules", "joint_space", "models", "safety", "can"});
    if (root["name"]) config.name = r.string(root["name"], "name");
    if (!root["urdf"]) r.fail(root, "urdf", "required key is missing");
    config.urdf = r.string(root["urdf"], "urdf");
    if (root["srdf"]) config.srdf = r.string(root["srdf"], "srdf");
    if (const YAML::Node pp = root["package_paths"]) {
      r.expect_map(pp, "package_paths");
      r.check_unique(pp, "package_paths");
      for (const auto& kv : pp) {
        const std::string name = r.key(kv, "package_paths");
        config.package_paths.emplace_back(name, r.string(kv.second, "package_paths." + name));
      }
    }
    if (const YAML::Node joints = root["joints"]) {
      if (!joints.IsSequence()) r.fail(joints, "joints", "expected a list of joint names");
      config.joint_order_line = r.line(joints);
      for (const auto& j : joints) config.joint_order.push_back(r.string(j, "joints"));
    }
    if (const YAML::Node sr = root["sampling_range"]) {
      r.expect_map(sr, "sampling_range");
      r.check_unique(sr, "sampling_range");
      for (const auto& kv : sr) {
        const std::string name = r.key(kv, "sampling_range");
        const Interval range = r.interval(kv.second, "sampling_range." + name);
        if (name == "default") {
          config.default_sampling_range = range;
        } else {
          config.sampling_range[name] = range;
          config.sampling_range_line[name] = r.line(kv.first);
        }
      }
    }
    if (const YAML::Node c = root["capsules"]) config.capsules = r.capsules(c, "capsules");
    if (const YAML::Node c = root["reference_capsules"]) config.reference_capsules = r.capsules(c, "reference_capsules");
    if (const YAML::Node js = root["joint_space"]) {
      r.expect_map(js, "joint_space");
      r.check_unique(js, "joint_space");
      for (const auto& kv : js) {
        const std::string pair = r.key(kv, "joint_space"), where = "joint_space." + pair;
        r.expect_map(kv.second, where);
        r.check_keys(kv.second, where, {"mirror_of", "signs", "offset"});
        if (kv.second["mirror_of"] && !kv.second["signs"]) r.fail(kv.second, where + ".signs", "required with mirror_of");
        if (kv.second["signs"] && !kv.second["mirror_of"]) r.fail(kv.second, where + ".mirror_of", "required with signs");
        RobotConfig::JointSpaceEntry m;
        if (kv.second["mirror_of"]) {
          m.source = r.string(kv.second["mirror_of"], where + ".mirror_of");
          if (m.source.empty()) r.fail(kv.second["mirror_of"], where + ".mirror_of", "expected a pair A|B");
          const YAML::Node signs = kv.second["signs"];
          if (!signs.IsSequence()) r.fail(signs, where + ".signs", "expected a list of 1 or -1, one per joint");
          for (const auto& v : signs) {
            const double sign = r.number(v, where + ".signs");
            if (sign != 1 && sign != -1) r.fail(v, where + ".signs", "expected 1 or -1");
            m.signs.push_back(sign);
          }
        }
        if (const YAML::Node o = kv.second["offset"]) {
          if (m.is_mirror()) r.fail(o, where + ".offset", "a mirror takes its source's offset; set it on " + m.source);
          m.offset = r.offset_kind(o, where + ".offset");
        }
        m.line = r.line(kv.first);
        config.joint_space[pair] = m;
      }
    }
    if (const YAML::Node models = root["models"]) {
      config.models = r.string(models, "models");
      if (config.models.empty()) r.fail(models, "models", "expected a folder name");
      config.models_line = r.line(models);
    }
    if (const YAML::Node safety = root["safety"]) config.safety = r.safety(safety);
    if (const YAML::Node can = root["can"]) config.can = parse_can_config(can, path);
    if (const YAML::Node ip = root["ignore_pairs"]) {
      if (!ip.IsSequence()) r.fail(ip, "ignore_pairs", "expected a list of [link, link] pairs");
      for (const auto& pair : ip) {
        if (!pair.IsSequence() || pair.size() != 2) r.fail(pair, "ignore_pairs", "expected [link, link]");
        config.ignore_pairs.emplace_back(r.string(pair[0], "ignore_pairs"), r.string(pair[1], "ignore_pairs"));
        config.ignore_pairs_line.push_back(r.line(pair));
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return config;
}

namespace {
bool is_yaml(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}
}  // namespace

Robot load_robot(const std::string& path, const LoadOptions& options) {
  Robot robot;
  ResourceResolver resolver;
  for (const std::string& mapping : options.package_paths) {
    auto [name, dir] = ResourceResolver::parse_mapping(mapping);
    resolver.add_package(name, fs::absolute(dir).lexically_normal().string(), "--package-path");
  }
  UrdfOptions urdf_options;
  if (is_yaml(path)) {
    robot.config = load_robot_config(path);
    const fs::path config_dir = fs::absolute(path).parent_path();
    for (const auto& [name, dir] : robot.config.package_paths) {
      const fs::path p(dir);
      resolver.add_package(name, (p.is_absolute() ? p : config_dir / p).lexically_normal().string(), path);
    }
    urdf_options.joint_order = robot.config.joint_order;
    urdf_options.joint_order_origin = path + ":" + std::to_string(robot.config.joint_order_line);
  } else {
    robot.config.path = "";
    robot.config.urdf = path;
  }
  if (options.use_ros_package_path) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) resolver.add_search_path_list(env, "ROS_PACKAGE_PATH");
  }
  if (robot.config.path.empty()) {
    robot.urdf_path = fs::absolute(path).lexically_normal().string();
  } else {
    // The config's urdf/srdf are relative to the config file.
    const std::string referrer = fs::absolute(path).string();
    robot.urdf_path = resolver.resolve(robot.config.urdf, referrer);
    if (!robot.config.srdf.empty()) robot.srdf_path = resolver.resolve(robot.config.srdf, referrer);
  }
  std::error_code ec;
  if (!fs::is_regular_file(robot.urdf_path, ec))
    throw InputError((robot.config.path.empty() ? robot.urdf_path : path + ": urdf: " + robot.urdf_path) + ": file not found");
  if (!robot.srdf_path.empty() && !fs::is_regular_file(robot.srdf_path, ec))
    throw InputError(path + ": srdf: " + robot.srdf_path + ": file not found");

  robot.model = load_urdf(robot.urdf_path, resolver, urdf_options);
  if (robot.config.name.empty()) robot.config.name = robot.model.name;

  Model& model = robot.model;
  for (int q = 0; q < model.nq(); ++q) {
    const Joint& joint = model.actuated_joint(q);
    Interval range = model.sampling_range[static_cast<std::size_t>(q)];
    if (robot.config.default_sampling_range) range = *robot.config.default_sampling_range;
    auto it = robot.config.sampling_range.find(joint.name);
    if (it != robot.config.sampling_range.end()) range = it->second;
    model.sampling_range[static_cast<std::size_t>(q)] = range;
  }
  for (const auto& [name, range] : robot.config.sampling_range) {
    const int j = model.joint_index(name);
    if (j < 0 || !model.joints[static_cast<std::size_t>(j)].actuated())
      throw InputError(path + ":" + std::to_string(robot.config.sampling_range_line[name]) + ": sampling_range." + name +
                       ": not an actuated joint");
  }
  for (const auto& [name, line] : robot.config.safety.torque_limit_line) {
    const int j = model.joint_index(name);
    if (j < 0 || !model.joints[static_cast<std::size_t>(j)].actuated())
      throw InputError(path + ":" + std::to_string(line) + ": safety.torque_limit." + name + ": not an actuated joint");
  }
  if (robot.config.can) check_can_joints(*robot.config.can, model);
  for (const auto* table : {&robot.config.capsules, &robot.config.reference_capsules}) {
    for (const auto& [link, pinned] : *table) {
      const std::string key = table == &robot.config.capsules ? "capsules." : "reference_capsules.";
      const int l = model.link_index(link);
      if (l < 0) throw InputError(path + ":" + std::to_string(pinned.line) + ": " + key + link + ": unknown link");
      const int parent = model.links[static_cast<std::size_t>(l)].parent_joint;
      if (parent >= 0 && !model.joints[static_cast<std::size_t>(parent)].actuated())
        throw InputError(path + ":" + std::to_string(pinned.line) + ": " + key + link +
                         ": link is fixed to its parent; give the capsule of the body it belongs to");
    }
  }
  for (std::size_t i = 0; i < robot.config.ignore_pairs.size(); ++i) {
    const auto& [a, b] = robot.config.ignore_pairs[i];
    const std::string at = path + ":" + std::to_string(robot.config.ignore_pairs_line[i]) + ": ignore_pairs: ";
    const int la = model.link_index(a), lb = model.link_index(b);
    if (la < 0) throw InputError(at + "unknown link '" + a + "'");
    if (lb < 0) throw InputError(at + "unknown link '" + b + "'");
    if (la == lb) throw InputError(at + "a link cannot be paired with itself ('" + a + "')");
    robot.ignored_pairs.emplace_back(std::min(la, lb), std::max(la, lb));
  }
  return robot;
}

}  // namespace hycol
