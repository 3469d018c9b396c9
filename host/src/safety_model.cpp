#include "hycol/safety_model.hpp"

#include "hycol/capsule_cover.hpp"
#include "hycol/triage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "hycol/bodies.hpp"
#include "hycol/c_tables.hpp"
#include "hycol/capsule_fit.hpp"
#include "hycol/error.hpp"
#include "hycol/mlp.hpp"
#include "hycol/model.h"  // the firmware's capacities
#include "hycol/triage.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace hycol {
namespace {

// The triage's choice of covers stays within what the firmware holds.
static_assert(TriageOptions{}.max_capsules == HYCOL_MAX_CAPSULES &&
                  TriageOptions{}.max_capsule_pairs == HYCOL_MAX_CAPSULE_PAIRS,
              "TriageOptions' max_capsules / max_capsule_pairs (hycol/triage.hpp) follow the firmware's capacities");

std::string model_file_content(const std::string& path);

// firmware/include/hycol/crc_stream.h hashes at most 128 bytes of a name.
constexpr std::size_t kMaxNameLength = 127;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const std::string& path) {
  const std::string text = read_bytes(path);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed JSON: " + e.what());
  }
}

bool is_c_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string join(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + "]";
}

std::string model_file_name(const std::string& pair) {
  std::string s = pair;
  std::replace(s.begin(), s.end(), '|', '+');
  return s + ".json";
}

// A network spec to suggest for `hycol train`, by joint count.
std::string suggested_spec(std::size_t joints) {
  switch (joints) {
    case 1: return "2,8,1";
    case 2: return "4,10,10,1";
    case 3: return "6,18,1";
    default: return "8,24,1";
  }
}

// "A|B" in byte order, or "" when not of that form.
std::string canonical_pair(const std::string& name) {
  const std::size_t bar = name.find('|');
  if (bar == std::string::npos || name.find('|', bar + 1) != std::string::npos) return "";
  return pair_name(name.substr(0, bar), name.substr(bar + 1));
}

std::string capacity_error(const std::string& what, std::size_t count, const char* macro, long limit) {
  const std::string header = std::string(macro).rfind("HYCOL_MLP_", 0) == 0 ? "mlp.h" : "model.h";
  return what + ": " + std::to_string(count) + " exceed the firmware's " + macro + " (" + std::to_string(limit) +
         ", firmware/include/hycol/" + header + ")";
}

struct Builder {
  const Robot& robot;
  const Model& model;
  SafetyModelDescription& d;
  std::string models_dir;
  std::vector<Body> bodies;
  std::map<std::string, int> body_by_name;  // root link name -> index into bodies
  json pairs;
  std::map<std::string, int> network_by_pair;
  std::map<std::string, std::pair<double, double>> offsets;  // source pair -> (certified, empirical)

  // The config's joint_space entry of a canonical pair name, or null.
  const RobotConfig::JointSpaceEntry* joint_space_entry(const std::string& name) const {
    for (const auto& [key, e] : robot.config.joint_space)
      if (canonical_pair(key) == name) return &e;
    return nullptr;
  }

  // The offset a trained pair's network (and its mirrors') subtracts.
  RobotConfig::Offset offset_policy(const std::string& source) const {
    const RobotConfig::JointSpaceEntry* e = joint_space_entry(source);
    return e && e->offset ? *e->offset : robot.config.safety.offset;
  }
  static const char* offset_name(RobotConfig::Offset o) {
    return o == RobotConfig::Offset::Certified ? "certified" : "empirical";
  }

  // The mirrors' own checks of a trained pair's network (`hycol mirror`'s
  // model files, copied to the models folder under each mirror's name): their
  // offsets and lost ranges on their own samples, in config order; read once.
  struct MirrorCheck {
    std::string pair, file;
    double offset_certified = 0, offset_empirical = 0, lost_pct = 0, lost_certified_pct = 0;
  };
  std::map<std::string, std::vector<MirrorCheck>> checks_by_source;
  const std::vector<MirrorCheck>& mirror_checks(const std::string& source) {
    const auto found = checks_by_source.find(source);
    if (found != checks_by_source.end()) return found->second;
    std::vector<MirrorCheck> checks;
    for (const auto& [key, e] : robot.config.joint_space) {
      if (!e.is_mirror() || canonical_pair(e.source) != source) continue;
      MirrorCheck m;
      m.pair = canonical_pair(key);
      m.file = model_file(m.pair);
      std::error_code ec;
      if (!fs::is_regular_file(m.file, ec)) continue;
      std::string field = "pair";
      try {
        const json j = read_json(m.file);
        if (j.at("pair").get<std::string>() != m.pair)
          throw InputError(m.file + ": pair: holds " + j.at("pair").get<std::string>() + ", not " + m.pair);
        field = "mirror_of";
        if (!j.contains("mirror_of") || canonical_pair(j.at("mirror_of").get<std::string>()) != source)
          throw InputError(m.file + ": mirror_of: " + m.pair + " mirrors " + source +
                           " in the config; this file is not `hycol mirror`'s check of it");
        for (auto [k, value] : {std::pair<const char*, double*>{"offset_certified", &m.offset_certified},
                                {"offset_empirical", &m.offset_empirical},
                                {"lost_range_pct", &m.lost_pct},
                                {"lost_range_pct_certified", &m.lost_certified_pct}}) {
          field = k;
          *value = j.at(k).get<double>();
          if (!std::isfinite(*value) || *value < 0) throw InputError(m.file + ": " + k + ": not a finite value >= 0");
        }
      } catch (const json::exception& ex) {
        throw InputError(m.file + ": " + field + ": " + ex.what());
      }
      checks.push_back(m);
    }
    return checks_by_source[source] = std::move(checks);
  }

  // How to make a trained pair's missing model file.
  std::string train_hint(const std::string& source, std::size_t joints) const {
    const std::string spec = suggested_spec(joints);
    std::string tag = "mlp-" + spec;
    std::replace(tag.begin(), tag.end(), ',', '-');
    return "make it with `hycol train " + d.config_path + " --pair '" + source + "' --model " + spec +
           " -o DIR` and copy DIR/" + tag + ".json to this file";
  }

  std::string model_file(const std::string& source) const {
    return (fs::path(models_dir) / model_file_name(source)).string();
  }

  [[noreturn]] void stale(const std::string& what) const {
    throw InputError(d.pairs_path + ": " + what + " (stale: rerun `hycol pairs " + d.config_path + "`)");
  }

  const Body& body(const std::string& name) const { return bodies[static_cast<std::size_t>(body_by_name.at(name))]; }

  std::vector<std::string> joint_names(const std::vector<int>& q) const {
    std::vector<std::string> names;
    for (int i : q) names.push_back(model.actuated_joint(i).name);
    return names;
  }

  // q indices between the two bodies of a canonical pair name; InputError via `fail` when a name is not a body.
  template <class Fail>
  std::vector<int> pair_joints(const std::string& pair, Fail&& fail) const {
    const std::size_t bar = pair.find('|');
    const std::string a = pair.substr(0, bar), b = pair.substr(bar + 1);
    for (const std::string& n : {a, b})
      if (!body_by_name.count(n)) fail("'" + n + "' is not a collision body of " + d.name);
    return joints_between(model, body(a).link, body(b).link);
  }

  void read_pairs() {
    if (!fs::is_regular_file(d.pairs_path))
      throw InputError(d.pairs_path + ": not found (write it with `hycol pairs " + d.config_path + "`)");
    pairs = read_json(d.pairs_path);
    try {
      if (!pairs.is_object()) stale("expected a JSON object");
      if (pairs.at("robot").get<std::string>() != d.name)
        stale("robot: '" + pairs.at("robot").get<std::string>() + "', not '" + d.name + "'");
      if (pairs.at("joints").get<std::vector<std::string>>() != d.joint_names)
        stale("joints: " + join(pairs.at("joints").get<std::vector<std::string>>()) + " differ from the config's " +
              join(d.joint_names));
      if (!pairs.at("pairs").is_array()) stale("pairs: expected a list");
      for (const json& p : pairs.at("pairs")) {
        const std::string name = p.at("name").get<std::string>();
        if (canonical_pair(name) != name) stale("pairs: '" + name + "' is not a pair name A|B in byte order");
        const std::vector<int> q = pair_joints(name, [&](const std::string& m) { stale("pairs: " + name + ": " + m); });
        if (p.at("joints").get<std::vector<std::string>>() != joint_names(q))
          stale("pairs: " + name + ": joints " + join(p.at("joints").get<std::vector<std::string>>()) +
                ", the robot has " + join(joint_names(q)) + " between the two bodies");
        const std::string cls = p.at("class").get<std::string>();
        if (cls != "capsule" && cls != "joint_space" && cls != "never" && cls != "always")
          stale("pairs: " + name + ": unknown class '" + cls + "'");
      }
    } catch (const json::exception& e) {
      stale(std::string("unexpected content: ") + e.what());
    }
  }

  Capsule<double> pairs_capsule(const std::string& body_name) {
    const std::string at = "capsules.links." + body_name;
    Capsule<double> c;
    try {
      const json& j = pairs.at("capsules").at("links");
      if (!j.contains(body_name)) stale(at + ": missing");
      const json& e = j.at(body_name);
      for (int k = 0; k < 3; ++k) {
        c.a[k] = e.at("a").at(static_cast<std::size_t>(k)).get<double>();
        c.b[k] = e.at("b").at(static_cast<std::size_t>(k)).get<double>();
      }
      if (e.at("a").size() != 3 || e.at("b").size() != 3) stale(at + ": a and b need 3 values");
      c.radius = e.at("radius").get<double>();
    } catch (const json::exception& ex) {
      stale(at + ": " + ex.what());
    }
    if (!(c.radius > 0) || !c.a.allFinite() || !c.b.allFinite()) stale(at + ": not a capsule");
    const auto pinned = robot.config.capsules.find(body_name);
    if (pinned != robot.config.capsules.end()) {
      const Capsule<double>& p = pinned->second.capsule;
      if ((p.a - c.a).norm() > 1e-12 || (p.b - c.b).norm() > 1e-12 || std::abs(p.radius - c.radius) > 1e-12)
        stale(at + ": differs from the capsule pinned at " + d.config_path + ":" + std::to_string(pinned->second.line));
    }
    const double excess = containment_excess(c, body_points(model, body(body_name)));
    if (excess > CapsuleFitOptions{}.tolerance) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.3g", excess);
      stale(at + ": does not contain the body's geometry (excess " + std::string(buffer) + " m)");
    }
    return c;
  }

  // The capsules the model uses for a body: its `cover` when the triage chose
  // one (a loose body, capsule_cover.hpp), else its one capsule.
  std::vector<Capsule<double>> pairs_capsules(const std::string& body_name) {
    const Capsule<double> one = pairs_capsule(body_name);
    const std::string at = "capsules.links." + body_name + ".cover";
    const json& e = pairs.at("capsules").at("links").at(body_name);
    if (!e.contains("cover")) return {one};
    if (robot.config.capsules.count(body_name)) stale(at + ": a pinned body has no cover");
    std::vector<Capsule<double>> cover;
    try {
      const json& list = e.at("cover");
      if (!list.is_array() || list.size() < 2) stale(at + ": expected a list of at least 2 capsules");
      for (const json& k : list) {
        Capsule<double> c;
        if (k.at("a").size() != 3 || k.at("b").size() != 3) stale(at + ": a and b need 3 values");
        for (int i = 0; i < 3; ++i) {
          c.a[i] = k.at("a").at(static_cast<std::size_t>(i)).get<double>();
          c.b[i] = k.at("b").at(static_cast<std::size_t>(i)).get<double>();
        }
        c.radius = k.at("radius").get<double>();
        if (!(c.radius > 0) || !c.a.allFinite() || !c.b.allFinite()) stale(at + ": not a capsule");
        cover.push_back(c);
      }
    } catch (const json::exception& ex) {
      stale(at + ": " + ex.what());
    }
    const double excess =
        cover_excess(cover, body_pieces(model, body(body_name), RobotCapsuleOptions{}.cover_max_edge));
    if (excess > CapsuleFitOptions{}.tolerance) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.3g", excess);
      stale(at + ": does not contain the body's geometry (excess " + std::string(buffer) + " m)");
    }
    return cover;
  }

  // The link at the top of `link`'s fixed chain and `link`'s frame in it.
  int kinematic_body(int link, Eigen::Isometry3d& in_body) const {
    in_body = Eigen::Isometry3d::Identity();
    for (;;) {
      const int pj = model.links[static_cast<std::size_t>(link)].parent_joint;
      if (pj < 0) return link;
      const Joint& j = model.joints[static_cast<std::size_t>(pj)];
      if (j.actuated()) return link;
      in_body = j.origin * in_body;
      link = j.parent_link;
    }
  }

  void check_revolute(int q) const {
    const Joint& j = model.actuated_joint(q);
    if (j.type == JointType::Prismatic)
      throw InputError(robot.urdf_path + ": prismatic joint " + j.name + " is not supported by the firmware model");
  }

  void build_frames(const std::set<int>& body_links) {
    std::set<int> needed;  // links, which are parents-first in index order
    for (int link : body_links) {
      for (int l = link; model.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
        needed.insert(l);
        const Joint& j = model.joints[static_cast<std::size_t>(model.links[static_cast<std::size_t>(l)].parent_joint)];
        Eigen::Isometry3d unused;
        l = kinematic_body(j.parent_link, unused);
      }
    }
    std::map<int, int> frame_of_link;
    std::vector<int> depth;
    for (int link : needed) {
      const Joint& j = model.joints[static_cast<std::size_t>(model.links[static_cast<std::size_t>(link)].parent_joint)];
      check_revolute(j.q_index);
      Eigen::Isometry3d in_parent;
      const int parent_link = kinematic_body(j.parent_link, in_parent);
      const Eigen::Isometry3d t = in_parent * j.origin;
      SafetyFrame f;
      f.link = model.links[static_cast<std::size_t>(link)].name;
      f.joint = j.name;
      f.q = j.q_index;
      f.parent = model.links[static_cast<std::size_t>(parent_link)].parent_joint < 0 ? -1 : frame_of_link.at(parent_link);
      f.origin = t.translation();
      f.rotation = t.linear();
      f.axis = j.axis.normalized();
      Eigen::Matrix3d k;
      k << 0, -f.axis.z(), f.axis.y(), f.axis.z(), 0, -f.axis.x(), -f.axis.y(), f.axis.x(), 0;
      f.a = f.rotation;
      f.b = f.rotation * k;
      f.c = f.rotation * k * k;
      depth.push_back(f.parent < 0 ? 1 : depth[static_cast<std::size_t>(f.parent)] + 1);
      if (depth.back() > HYCOL_MAX_DEPTH)
        throw InputError(d.config_path + ": frame " + f.link + " is " + std::to_string(depth.back()) +
                         " frames from the root, beyond the firmware's HYCOL_MAX_DEPTH (" +
                         std::to_string(HYCOL_MAX_DEPTH) + ", firmware/include/hycol/model.h)");
      frame_of_link[link] = static_cast<int>(d.frames.size());
      d.frames.push_back(f);
    }
    for (int link : body_links) {
      SafetyCapsule c;
      c.body = model.links[static_cast<std::size_t>(link)].name;
      c.frame = model.links[static_cast<std::size_t>(link)].parent_joint < 0 ? -1 : frame_of_link.at(link);
      for (const Capsule<double>& k : pairs_capsules(c.body)) {
        c.capsule = k;
        d.capsules.push_back(c);
      }
    }
  }

  int network(const std::string& source, const std::vector<int>& joints) {
    const auto found = network_by_pair.find(source);
    if (found != network_by_pair.end()) return found->second;
    const std::string file = model_file(source);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      bool is_source = false;
      for (const auto& [key, m] : robot.config.joint_space)
        is_source = is_source || (m.is_mirror() && canonical_pair(m.source) == source);
      throw InputError(file + ": missing: the trained network of " + source + " (" + train_hint(source, joints.size()) +
                       (is_source ? "" : ", or declare the pair a joint_space mirror_of another in " + d.config_path) + ")");
    }
    const json j = read_json(file);
    SafetyNetwork net;
    net.pair = source;
    net.file = file;
    std::string field = "pair";
    try {
      if (!j.is_object()) throw InputError(file + ": expected a JSON object (the <tag>.json of `hycol train`)");
      if (j.at("pair").get<std::string>() != source)
        throw InputError(file + ": pair: holds " + j.at("pair").get<std::string>() + ", not " + source);
      field = "joints";
      const auto trained = j.at("joints").get<std::vector<std::string>>();
      if (trained != joint_names(joints))
        throw InputError(file + ": joints: " + join(trained) + ", but " + source + " is over " + join(joint_names(joints)) +
                         " (the model was trained for another robot or pair)");
      field = "model_data.kind";
      const json& data = j.at("model_data");
      const std::string kind = data.at("kind").get<std::string>();
      if (kind != "mlp")
        throw InputError(file + ": model_data.kind: '" + kind +
                         "' is not supported by the firmware, which runs only \"mlp\" networks (hycol train --model " +
                         suggested_spec(joints.size()) + ")");
      field = "model_data.layers";
      net.layers = data.at("layers").get<std::vector<int>>();
      const std::size_t n = joints.size();
      if (net.layers.size() < 2 || net.layers.front() != static_cast<int>(2 * n) || net.layers.back() != 1)
        throw InputError(file + ": model_data.layers: " + std::to_string(net.layers.size()) +
                         " sizes; expected [" + std::to_string(2 * n) + ", ..., 1] for " + std::to_string(n) + " joints");
      if (net.layers.size() > HYCOL_MLP_MAX_LAYERS)
        throw InputError(file + ": model_data.layers: " +
                         capacity_error("layer sizes", net.layers.size(), "HYCOL_MLP_MAX_LAYERS", HYCOL_MLP_MAX_LAYERS));
      for (int size : net.layers) {
        if (size < 1) throw InputError(file + ": model_data.layers: sizes must be positive");
        if (size > HYCOL_MLP_MAX_WIDTH)
          throw InputError(file + ": model_data.layers: " +
                           capacity_error("units in a layer", static_cast<std::size_t>(size), "HYCOL_MLP_MAX_WIDTH",
                                          HYCOL_MLP_MAX_WIDTH));
      }
      field = "model_data.parameters";
      const auto p = data.at("parameters").get<std::vector<double>>();
      if (p.size() != mlp_parameter_count(net.layers))
        throw InputError(file + ": model_data.parameters: " + std::to_string(p.size()) + " values, the layers need " +
                         std::to_string(mlp_parameter_count(net.layers)));
      for (double v : p)
        if (!std::isfinite(v)) throw InputError(file + ": model_data.parameters: not finite");
      net.parameters = Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size()));
      field = "offset_certified";
      const double certified = j.at("offset_certified").get<double>();
      field = "offset_empirical";
      const double empirical = j.at("offset_empirical").get<double>();
      if (!std::isfinite(certified) || !std::isfinite(empirical))
        throw InputError(file + ": offset_certified / offset_empirical: not finite");
      offsets[source] = {certified, empirical};
    } catch (const json::exception& e) {
      throw InputError(file + ": " + field + ": " + e.what());
    }
    network_by_pair[source] = static_cast<int>(d.networks.size());
    d.networks.push_back(net);
    return network_by_pair[source];
  }

  void build_joint_space_pair(const std::string& name) {
    SafetyJointSpacePair p;
    p.name = name;
    p.joints = pair_joints(name, [&](const std::string& m) { stale("pairs: " + name + ": " + m); });
    for (int q : p.joints) check_revolute(q);
    if (p.joints.size() > HYCOL_MLP_MAX_JOINTS)
      throw InputError(d.pairs_path + ": " + name + ": " +
                       capacity_error("joints", p.joints.size(), "HYCOL_MLP_MAX_JOINTS", HYCOL_MLP_MAX_JOINTS));
    const RobotConfig::JointSpaceEntry* entry = joint_space_entry(name);
    const RobotConfig::JointSpaceEntry* mirror = entry && entry->is_mirror() ? entry : nullptr;
    std::string source = name;
    std::vector<int> source_joints = p.joints;
    p.signs.assign(p.joints.size(), 1);
    if (mirror) {
      const std::string at = d.config_path + ":" + std::to_string(mirror->line) + ": joint_space." + name;
      source = canonical_pair(mirror->source);
      if (source.empty()) throw InputError(at + ".mirror_of: '" + mirror->source + "' is not a pair A|B");
      if (source == name) throw InputError(at + ".mirror_of: a pair cannot mirror itself");
      const RobotConfig::JointSpaceEntry* source_entry = joint_space_entry(source);
      if (source_entry && source_entry->is_mirror())
        throw InputError(at + ".mirror_of: " + source + " is itself a mirror; name the trained pair");
      source_joints = pair_joints(source, [&](const std::string& m) { throw InputError(at + ".mirror_of: " + m); });
      if (mirror->signs.size() != p.joints.size() || source_joints.size() != p.joints.size())
        throw InputError(at + ".signs: " + std::to_string(mirror->signs.size()) + " signs for " +
                         std::to_string(p.joints.size()) + " joints (source " + source + " has " +
                         std::to_string(source_joints.size()) + ")");
      for (std::size_t i = 0; i < p.signs.size(); ++i) p.signs[i] = mirror->signs[i] < 0 ? -1 : 1;
      p.mirror_of = source;
    }
    p.network = network(source, source_joints);
    const auto& o = offsets.at(source);
    const RobotConfig::Offset policy = offset_policy(source);
    const bool certified = policy == RobotConfig::Offset::Certified;
    p.offset = certified ? o.first : o.second;
    // One network serves the source and its mirrors, so every pair using it
    // takes the largest offset any of their own checks asks for: the checks'
    // samples pooled (an empirical offset is an estimate from samples, and
    // the meshes are mirror images only up to modelling detail).
    for (const MirrorCheck& check : mirror_checks(source)) {
      p.offset = std::max(p.offset, certified ? check.offset_certified : check.offset_empirical);
      if (check.pair == name) p.mirror_check = check.file;
    }
    p.offset_kind = offset_name(policy);
    d.joint_space_pairs.push_back(p);
  }

  // A capsule pair the config names under joint_space: its network's lost
  // range (the largest of the model file's and its mirrors' checks', at the
  // pair's offset policy) against the capsules'.
  SafetyModelChoice choose(const std::string& name, const json& pair) {
    const RobotConfig::JointSpaceEntry* entry = joint_space_entry(name);
    SafetyModelChoice c;
    c.pair = name;
    c.network_pair = entry->is_mirror() ? canonical_pair(entry->source) : name;
    const RobotConfig::Offset policy = offset_policy(c.network_pair);
    c.offset_kind = offset_name(policy);
    const std::string file = model_file(c.network_pair);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw InputError(file + ": missing: the trained network of " + c.network_pair + ", which " + d.config_path +
                       " names under joint_space (" +
                       train_hint(c.network_pair, pair_joints(c.network_pair, [&](const std::string& m) { stale(m); }).size()) +
                       ", or remove the entry to keep the triage's capsules)");
    const char* field = policy == RobotConfig::Offset::Certified ? "lost_range_pct_certified" : "lost_range_pct";
    try {
      c.network_lost_pct = read_json(file).at(field).get<double>();
    } catch (const json::exception& e) {
      throw InputError(file + ": " + field + ": " + e.what());
    }
    // Every pair on the network takes the pooled offset (build_joint_space_pair):
    // the largest of the checks' figures stands for each of them.
    for (const MirrorCheck& check : mirror_checks(c.network_pair))
      c.network_lost_pct = std::max(c.network_lost_pct, policy == RobotConfig::Offset::Certified
                                                            ? check.lost_certified_pct
                                                            : check.lost_pct);
    try {
      c.capsule_lost_pct = 100.0 * pair.at("capsule_false_positive_rate").get<double>();
    } catch (const json::exception& e) {
      stale("pairs: " + name + ": capsule_false_positive_rate: " + e.what());
    }
    if (!std::isfinite(c.network_lost_pct) || c.network_lost_pct < 0)
      throw InputError(file + ": " + field + ": not a percentage");
    c.joint_space = c.network_lost_pct < c.capsule_lost_pct;
    return c;
  }

  void build_torque_limits() {
    const RobotConfig::Safety& s = robot.config.safety;
    for (int q = 0; q < model.nq(); ++q) {
      const Joint& j = model.actuated_joint(q);
      const auto it = s.torque_limit.find(j.name);
      if (it != s.torque_limit.end()) {
        d.torque_limit.push_back(it->second);
        d.torque_limit_source.push_back("safety.torque_limit." + j.name);
      } else if (s.torque_limit_default) {
        d.torque_limit.push_back(*s.torque_limit_default);
        d.torque_limit_source.push_back("safety.torque_limit");
      } else if (std::isfinite(j.effort_limit) && j.effort_limit > 0) {
        d.torque_limit.push_back(j.effort_limit);
        d.torque_limit_source.push_back("URDF effort limit");
      } else {
        throw InputError(d.config_path + ": safety.torque_limit: joint " + j.name +
                         " has no finite effort limit in the URDF; give safety.torque_limit (N m: a number, or default: / " +
                         j.name + ": entries)");
      }
    }
  }

  // A file's name in the hash: relative to the config's folder when inside it,
  // else its package:// URL when it has one (so the hash does not depend on
  // where the package lives), else relative to the config's folder.
  std::string input_name(const std::string& path, const std::string& uri) const {
    const fs::path dir = fs::absolute(fs::path(d.config_path)).parent_path().lexically_normal();
    const fs::path rel = fs::absolute(path).lexically_normal().lexically_relative(dir);
    const bool outside = rel.empty() || *rel.begin() == "..";
    if (outside && uri.rfind("package://", 0) == 0) return uri;
    return rel.empty() ? fs::absolute(path).string() : rel.generic_string();
  }

  void collect_inputs() {
    d.inputs.push_back({input_name(d.config_path, ""), d.config_path, ""});
    d.inputs.push_back({input_name(robot.urdf_path, robot.config.urdf), robot.urdf_path, ""});
    std::set<std::string> seen;
    for (const CollisionElement& e : model.collision) {
      const auto* mesh = std::get_if<Mesh>(&e.shape);
      if (!mesh || !seen.insert(mesh->path).second) continue;
      d.inputs.push_back({input_name(mesh->path, mesh->uri), mesh->path, ""});
    }
    // The pairs file and the model files are named by role, not by where they
    // are: the same inputs from another folder (the demo's build/demo/) give
    // the same tables.
    if (robot.config.can && fs::absolute(robot.config.can->file).lexically_normal() !=
                                fs::absolute(d.config_path).lexically_normal())
      d.inputs.push_back({input_name(robot.config.can->file, ""), robot.config.can->file, ""});
    d.inputs.push_back({"pairs.json", d.pairs_path, ""});
    for (const SafetyNetwork& n : d.networks)
      d.inputs.push_back({"models/" + fs::path(n.file).filename().generic_string(), n.file, model_file_content(n.file)});
    // The mirrors' checks that set a network's offset, after the networks.
    for (const SafetyNetwork& n : d.networks)
      for (const MirrorCheck& c : mirror_checks(n.pair))
        d.inputs.push_back({"models/" + fs::path(c.file).filename().generic_string(), c.file, model_file_content(c.file)});
    // The per-pair choices between capsules and a network: the figures they
    // were made on (a network file that lost, and so is not among the
    // networks, still decided the tables).
    if (!d.model_choices.empty()) {
      json choices = json::array();
      for (const SafetyModelChoice& c : d.model_choices)
        choices.push_back({c.pair, c.network_pair, c.offset_kind, c.capsule_lost_pct, c.network_lost_pct, c.joint_space});
      d.inputs.push_back({"model choices", "", choices.dump()});
    }
    d.content_hash = safety_content_hash(d.generator_version, d.inputs);
  }
};

// What of a `hycol train` model file the tables are made of, as canonical
// JSON: not its timings (sample_seconds, train_seconds, evaluation_ns, ...).
std::string model_file_content(const std::string& path) {
  const nlohmann::json m = nlohmann::json::parse(read_bytes(path));
  nlohmann::json used = nlohmann::json::object();
  for (const char* key : {"pair", "joints", "model_data", "offset_certified", "offset_empirical"})
    if (m.contains(key)) used[key] = m.at(key);
  return used.dump();
}

}  // namespace

std::vector<std::string> SafetyModelDescription::pair_names() const {
  std::vector<std::string> names;
  for (const auto& p : capsule_pairs) names.push_back(p.name);
  for (const auto& p : joint_space_pairs) names.push_back(p.name);
  return names;
}

std::string safety_models_dir(const Robot& robot, const std::string& models_dir) {
  if (!models_dir.empty()) return models_dir;
  const fs::path dir = fs::path(robot.config.path).parent_path();
  const std::string models = robot.config.models.empty() ? "models" : robot.config.models;
  const fs::path p(models);
  return (p.is_absolute() ? p : dir / p).string();
}

std::string safety_content_hash(const std::string& generator_version, const std::vector<SafetyInput>& inputs) {
  Fnv1a64 h;
  h.update(generator_version);
  h.update(std::string(1, '\0'));
  for (const SafetyInput& in : inputs) {
    const std::string bytes = in.content.empty() ? read_bytes(in.path) : in.content;
    h.update(in.name);
    h.update(std::string(1, '\0'));
    std::string size(8, '\0');
    for (int k = 0; k < 8; ++k) size[static_cast<std::size_t>(k)] = static_cast<char>((bytes.size() >> (8 * k)) & 0xFFu);
    h.update(size);
    h.update(bytes);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h.value()));
  return hex;
}

SafetyModelDescription describe_safety_model(const Robot& robot, const std::string& models_dir,
                                             const std::string& pairs_path) {
  const RobotConfig& config = robot.config;
  if (config.path.empty())
    throw InputError(robot.urdf_path + ": hycol generate needs a robot config (robot.yaml, with pairs.json beside it), not a bare URDF");
  const Model& model = robot.model;
  SafetyModelDescription d;
  d.name = config.name;
  d.generator_version = std::string("hycol ") + HYCOL_VERSION;
  d.config_path = config.path;
  d.urdf_path = robot.urdf_path;
  d.pairs_path = pairs_path.empty() ? (fs::path(config.path).parent_path() / "pairs.json").string() : pairs_path;
  if (!is_c_identifier(d.name))
    throw InputError(config.path + ": name: '" + d.name +
                     "' is not a C identifier (letters, digits and _; the generated symbols are hycol_<name>_f32, ...)");
  for (int q = 0; q < model.nq(); ++q) d.joint_names.push_back(model.actuated_joint(q).name);
  if (d.joint_names.empty()) throw InputError(config.path + ": the robot has no actuated joint");
  if (d.joint_names.size() > HYCOL_MAX_JOINTS)
    throw InputError(config.path + ": " + capacity_error("actuated joints", d.joint_names.size(), "HYCOL_MAX_JOINTS", HYCOL_MAX_JOINTS));
  for (const std::string& n : d.joint_names)
    if (n.size() > kMaxNameLength)
      throw InputError(robot.urdf_path + ": joint name '" + n + "' is longer than the firmware's 127 characters");
  d.capsule_gains = config.safety.capsule;
  d.joint_space_gains = config.safety.joint_space;
  d.offset_kind = config.safety.offset == RobotConfig::Offset::Certified ? "certified" : "empirical";

  Builder b{robot, model, d, safety_models_dir(robot, models_dir), collision_bodies(model), {}, {}, {}, {}, {}};
  for (std::size_t i = 0; i < b.bodies.size(); ++i)
    b.body_by_name[model.links[static_cast<std::size_t>(b.bodies[i].link)].name] = static_cast<int>(i);
  b.read_pairs();

  std::set<int> capsule_links;  // body root links, in link order
  std::vector<std::string> capsule_pair_names, joint_space_names;
  for (const json& p : b.pairs.at("pairs")) {
    const std::string name = p.at("name").get<std::string>(), cls = p.at("class").get<std::string>();
    std::string taken = cls;
    if (cls == "capsule" && b.joint_space_entry(name)) {
      d.model_choices.push_back(b.choose(name, p));
      if (d.model_choices.back().joint_space) taken = "joint_space";
    }
    if (taken == "capsule") {
      capsule_pair_names.push_back(name);
      const std::size_t bar = name.find('|');
      capsule_links.insert(b.body(name.substr(0, bar)).link);
      capsule_links.insert(b.body(name.substr(bar + 1)).link);
    } else if (taken == "joint_space") {
      joint_space_names.push_back(name);
    }
  }
  for (const auto* names : {&capsule_pair_names, &joint_space_names})
    for (const std::string& n : *names)
      if (n.size() > kMaxNameLength) throw InputError(d.pairs_path + ": pair name '" + n + "' is longer than 127 characters");
  if (capsule_pair_names.empty() && joint_space_names.empty())
    throw InputError(d.pairs_path + ": no pair of class capsule or joint_space: nothing for the firmware to check");
  if (joint_space_names.size() > HYCOL_MAX_JOINT_SPACE_PAIRS)
    throw InputError(d.pairs_path + ": " + capacity_error("joint_space pairs", joint_space_names.size(),
                                                          "HYCOL_MAX_JOINT_SPACE_PAIRS", HYCOL_MAX_JOINT_SPACE_PAIRS));
  b.build_frames(capsule_links);
  if (d.capsules.size() > HYCOL_MAX_CAPSULES)
    throw InputError(d.pairs_path + ": " + capacity_error("capsules (of the bodies of capsule pairs, covers counted whole)",
                                                          d.capsules.size(), "HYCOL_MAX_CAPSULES", HYCOL_MAX_CAPSULES));
  if (d.frames.size() > HYCOL_MAX_FRAMES)
    throw InputError(d.config_path + ": " + capacity_error("frames", d.frames.size(), "HYCOL_MAX_FRAMES", HYCOL_MAX_FRAMES));
  // A body pair is every pair of their capsules (one each, unless a cover),
  // all under the body pair's name.
  std::map<std::string, std::vector<int>> capsules_of_body;
  for (std::size_t i = 0; i < d.capsules.size(); ++i) capsules_of_body[d.capsules[i].body].push_back(static_cast<int>(i));
  for (const std::string& n : capsule_pair_names) {
    const std::size_t bar = n.find('|');
    for (int ca : capsules_of_body.at(n.substr(0, bar)))
      for (int cb : capsules_of_body.at(n.substr(bar + 1))) d.capsule_pairs.push_back({n, ca, cb});
  }
  if (d.capsule_pairs.size() > HYCOL_MAX_CAPSULE_PAIRS)
    throw InputError(d.pairs_path + ": " + capacity_error("capsule pairs (covers counted per capsule)", d.capsule_pairs.size(),
                                                          "HYCOL_MAX_CAPSULE_PAIRS", HYCOL_MAX_CAPSULE_PAIRS));
  for (const std::string& n : joint_space_names) b.build_joint_space_pair(n);
  if (d.networks.size() > HYCOL_MAX_NETWORKS)
    throw InputError(b.models_dir + ": " + capacity_error("networks", d.networks.size(), "HYCOL_MAX_NETWORKS", HYCOL_MAX_NETWORKS));
  b.build_torque_limits();
  if (robot.config.can) {
    d.can = *robot.config.can;
    d.can_plan = plan_can_buses(*d.can);
  }
  b.collect_inputs();
  return d;
}

}  // namespace hycol
