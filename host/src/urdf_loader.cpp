#include "hycol/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <locale>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "hycol/det_math.hpp"
#include "hycol/error.hpp"
#include "hycol/mesh_loader.hpp"

namespace hycol {
namespace {

// urdfdom reports problems through console_bridge; keep the first error so that
// it becomes part of our one-line message instead of noise on stderr.
class CapturingOutput : public console_bridge::OutputHandler {
 public:
  CapturingOutput() { console_bridge::useOutputHandler(this); }
  ~CapturingOutput() override { console_bridge::restorePreviousOutputHandler(); }
  CapturingOutput(const CapturingOutput&) = delete;
  CapturingOutput& operator=(const CapturingOutput&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// urdfdom turns rpy into a quaternion with libm's sin and cos, whose last bits
// follow the CPU (hycol/det_math.hpp): the rotation is rebuilt here from the
// rpy text, R = Rz(yaw)·Ry(pitch)·Rx(roll), with the deterministic sincos.
// `rpy` is the attribute's text (null: none, the identity).
Eigen::Isometry3d to_isometry(const urdf::Pose& pose, const char* rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  double angle[3] = {0, 0, 0};
  if (rpy != nullptr) {
    std::istringstream in(rpy);
    in.imbue(std::locale::classic());
    if (!(in >> angle[0] >> angle[1] >> angle[2])) {
      // urdfdom accepted it: keep its quaternion.
      const Eigen::Quaterniond r(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
      t.linear() = r.normalized().toRotationMatrix();
      return t;
    }
  }
  double s[3], c[3];
  for (int i = 0; i < 3; ++i) det::sincos(angle[i], &s[i], &c[i]);
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, c[0], -s[0], 0, s[0], c[0];
  ry << c[1], 0, s[1], 0, 1, 0, -s[1], 0, c[1];
  rz << c[2], -s[2], 0, s[2], c[2], 0, 0, 0, 1;
  t.linear() = rz * (ry * rx);
  return t;
}

const char* origin_rpy(const TiXmlElement* parent) {
  const TiXmlElement* origin = parent ? parent->FirstChildElement("origin") : nullptr;
  return origin ? origin->Attribute("rpy") : nullptr;
}

struct XmlFacts {
  std::vector<std::string> joint_order;  // document order
  std::map<std::string, int> joint_line;
  std::map<std::string, int> link_line;
  // <origin rpy> texts (absent: no entry / null), kept for to_isometry.
  std::map<std::string, std::string> joint_rpy;
  std::map<std::string, std::vector<std::optional<std::string>>> collision_rpy;  // per link, in order
};

// First pass with tinyxml: XML errors with their line, document order of the
// joints (urdfdom keeps them in a map) and line numbers for later messages.
XmlFacts read_xml_facts(const std::string& path, const std::string& text) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    throw InputError(path + ":" + std::to_string(doc.ErrorRow()) + ": malformed XML: " + doc.ErrorDesc());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw InputError(path + ": malformed URDF: no <robot> element");
  XmlFacts facts;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) throw InputError(path + ":" + std::to_string(e->Row()) + ": <joint> without a name");
    facts.joint_order.emplace_back(name);
    if (const char* rpy = origin_rpy(e)) facts.joint_rpy[name] = rpy;
    facts.joint_line[name] = e->Row();
    if (e->FirstChildElement("mimic") != nullptr)
      throw InputError(path + ":" + std::to_string(e->Row()) + ": joint '" + name +
                       "': mimic joints are not supported yet");
  }
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    facts.link_line[name] = e->Row();
    auto& rpys = facts.collision_rpy[name];
    for (const TiXmlElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const char* rpy = origin_rpy(c);
      rpys.push_back(rpy ? std::optional<std::string>(rpy) : std::nullopt);
    }
  }
  return facts;
}

std::string where(const std::string& path, const std::map<std::string, int>& lines, const std::string& name) {
  auto it = lines.find(name);
  return it == lines.end() ? path : path + ":" + std::to_string(it->second);
}

}  // namespace

void compute_support(Model& model) {
  const std::size_t nq = model.actuated.size();
  model.moves.assign(model.links.size(), std::vector<bool>(nq, false));
  // Parents come first, so each link inherits its parent's set, plus its own joint.
  for (const Joint& joint : model.joints) {
    auto& child = model.moves[static_cast<std::size_t>(joint.child_link)];
    child = model.moves[static_cast<std::size_t>(joint.parent_link)];
    if (joint.actuated()) child[static_cast<std::size_t>(joint.q_index)] = true;
  }
}

Model load_urdf(const std::string& urdf_path, const ResourceResolver& resolver, const UrdfOptions& options) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw InputError(urdf_path + ": cannot open URDF file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const XmlFacts facts = read_xml_facts(urdf_path, text);

  urdf::ModelInterfaceSharedPtr urdf;
  {
    CapturingOutput capture;
    urdf = urdf::parseURDF(text);
    if (!urdf)
      throw InputError(urdf_path + ": malformed URDF: " +
                       (capture.first_error.empty() ? "urdfdom rejected the file" : one_line(capture.first_error)));
  }
  urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) throw InputError(urdf_path + ": malformed URDF: no root link");

  Model model;
  model.name = urdf->getName();
  std::map<std::string, int> document_rank;
  for (std::size_t i = 0; i < facts.joint_order.size(); ++i) document_rank[facts.joint_order[i]] = static_cast<int>(i);

  // Depth-first pre-order from the root with an explicit stack, children in
  // document order: the model layout is deterministic and each leg's links are
  // contiguous.
  struct Pending {
    urdf::JointSharedPtr joint;  // null for the root
    std::size_t parent_link;
  };
  std::vector<urdf::LinkConstSharedPtr> urdf_links;
  std::vector<Pending> stack{{nullptr, 0}};
  while (!stack.empty()) {
    const Pending item = stack.back();
    stack.pop_back();
    urdf::LinkConstSharedPtr link = item.joint ? urdf->getLink(item.joint->child_link_name) : root;
    const std::size_t link_index = model.links.size();
    model.links.push_back({link->name, -1, {}});
    urdf_links.push_back(link);
    if (item.joint) {
      const urdf::JointSharedPtr& uj = item.joint;
      const std::size_t parent_index = item.parent_link;
      const std::string at = where(urdf_path, facts.joint_line, uj->name);
      Joint joint;
      joint.name = uj->name;
      joint.parent_link = static_cast<int>(parent_index);
      joint.child_link = static_cast<int>(link_index);
      const auto rpy = facts.joint_rpy.find(uj->name);
      joint.origin = to_isometry(uj->parent_to_joint_origin_transform,
                                 rpy == facts.joint_rpy.end() ? nullptr : rpy->second.c_str());
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: joint.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: joint.type = JointType::Prismatic; break;
        case urdf::Joint::FIXED: joint.type = JointType::Fixed; break;
        case urdf::Joint::FLOATING:
          // Self-collision depends only on the actuated joints: a floating base is
          // the identity here. Anywhere else it would be a free body we cannot model.
          if (parent_index != 0)
            throw InputError(at + ": joint '" + uj->name + "': floating joints are supported only at the root");
          joint.type = JointType::Fixed;
          joint.origin.setIdentity();
          break;
        case urdf::Joint::PLANAR:
          throw InputError(at + ": joint '" + uj->name + "': planar joints are not supported");
        default: throw InputError(at + ": joint '" + uj->name + "': unknown joint type");
      }
      if (uj->mimic) throw InputError(at + ": joint '" + uj->name + "': mimic joints are not supported yet");
      if (joint.type != JointType::Fixed) {
        Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
        if (!axis.allFinite() || axis.norm() < 1e-9)
          throw InputError(at + ": joint '" + uj->name + "': axis must be a non-zero vector");
        joint.axis = axis.normalized();
        if (uj->limits) {
          if (joint.type != JointType::Continuous) joint.limits = {uj->limits->lower, uj->limits->upper};
          if (uj->limits->velocity > 0) joint.velocity_limit = uj->limits->velocity;
          if (uj->limits->effort > 0) joint.effort_limit = uj->limits->effort;
        } else if (joint.type != JointType::Continuous) {
          throw InputError(at + ": joint '" + uj->name + "': <limit> is required for " +
                           joint_type_name(joint.type) + " joints");
        }
        if (joint.type != JointType::Continuous && !(joint.limits.lower < joint.limits.upper))
          throw InputError(at + ": joint '" + uj->name + "': limit lower must be below upper");
      }
      model.links[link_index].parent_joint = static_cast<int>(model.joints.size());
      model.joints.push_back(joint);
    }
    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(),
              [&](const auto& a, const auto& b) { return document_rank[a->name] < document_rank[b->name]; });
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back({*it, link_index});
  }
  // Actuated order.
  std::vector<std::string> order = options.joint_order;
  const std::string order_at = options.joint_order_origin.empty() ? urdf_path : options.joint_order_origin;
  std::set<std::string> actuated_names;
  for (const Joint& j : model.joints)
    if (j.type != JointType::Fixed) actuated_names.insert(j.name);
  if (order.empty()) {
    for (const std::string& name : facts.joint_order)
      if (actuated_names.count(name)) order.push_back(name);
  } else {
    std::set<std::string> seen;
    for (const std::string& name : order) {
      if (!actuated_names.count(name))
        throw InputError(order_at + ": joints: '" + name + "' is not an actuated joint of " + urdf_path);
      if (!seen.insert(name).second) throw InputError(order_at + ": joints: '" + name + "' listed twice");
    }
    for (const std::string& name : actuated_names)
      if (!seen.count(name)) throw InputError(order_at + ": joints: actuated joint '" + name + "' is missing");
  }
  for (const std::string& name : order) {
    const int j = model.joint_index(name);
    Joint& joint = model.joints[static_cast<std::size_t>(j)];
    joint.q_index = static_cast<int>(model.actuated.size());
    model.actuated.push_back(j);
    Interval range = joint.limits;
    if (!std::isfinite(range.lower) || !std::isfinite(range.upper)) {
      if (joint.type == JointType::Prismatic)
        throw InputError(order_at + ": joint '" + name + "': prismatic joint needs finite limits");
      range = {-M_PI, M_PI};
    }
    model.sampling_range.push_back(range);
  }

  // Collision geometry.
  MeshCache meshes;
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const urdf::LinkConstSharedPtr& ul = urdf_links[l];
    const std::string at = where(urdf_path, facts.link_line, ul->name);
    int element_number = 0;
    for (const urdf::CollisionSharedPtr& uc : ul->collision_array) {
      ++element_number;
      if (!uc || !uc->geometry) throw InputError(at + ": link '" + ul->name + "': <collision> without geometry");
      CollisionElement element;
      element.link = static_cast<int>(l);
      element.name = uc->name.empty() ? ul->name + "#" + std::to_string(element_number) : uc->name;
      const auto rpys = facts.collision_rpy.find(ul->name);
      const std::optional<std::string>* rpy =
          rpys != facts.collision_rpy.end() && static_cast<std::size_t>(element_number) <= rpys->second.size()
              ? &rpys->second[static_cast<std::size_t>(element_number - 1)]
              : nullptr;
      element.origin = to_isometry(uc->origin, rpy && *rpy ? (*rpy)->c_str() : nullptr);
      const urdf::Geometry& g = *uc->geometry;
      auto positive = [&](double v, const char* what) {
        if (!(v > 0) || !std::isfinite(v))
          throw InputError(at + ": link '" + ul->name + "': " + what + " must be positive");
        return v;
      };
      switch (g.type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(g);
          element.shape = Box{Eigen::Vector3d(positive(b.dim.x, "box size"), positive(b.dim.y, "box size"),
                                              positive(b.dim.z, "box size"))};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(g);
          element.shape = Cylinder{positive(c.radius, "cylinder radius"), positive(c.length, "cylinder length")};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(g);
          element.shape = Sphere{positive(s.radius, "sphere radius")};
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(g);
          Mesh mesh;
          mesh.uri = m.filename;
          mesh.scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
          if (!mesh.scale.allFinite() || mesh.scale.cwiseAbs().minCoeff() <= 0)
            throw InputError(at + ": link '" + ul->name + "': mesh scale must be non-zero");
          try {
            mesh.path = resolver.resolve(m.filename, urdf_path);
            mesh.data = meshes.get(mesh.path, mesh.scale);
          } catch (const InputError& e) {
            // The resolver names the URDF itself; `at` already does, with the line.
            std::string what = e.what();
            if (what.rfind(urdf_path + ": ", 0) == 0) what.erase(0, urdf_path.size() + 2);
            throw InputError(at + ": link '" + ul->name + "': " + what);
          }
          element.shape = std::move(mesh);
          break;
        }
        default: throw InputError(at + ": link '" + ul->name + "': unsupported geometry type");
      }
      model.links[l].collision.push_back(static_cast<int>(model.collision.size()));
      model.collision.push_back(std::move(element));
    }
  }
  compute_support(model);
  return model;
}

}  // namespace hycol
