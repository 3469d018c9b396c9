#include "hycol/firmware_model.hpp"

#include <cmath>
#include <string>

#include "hycol/error.hpp"
#include "hycol/safety_model.hpp"

namespace hycol {

namespace {

std::string code_name(int32_t code) {
  switch (code) {
    case HYCOL_ERROR_ARGUMENT: return "HYCOL_ERROR_ARGUMENT";
    case HYCOL_ERROR_MODEL: return "HYCOL_ERROR_MODEL";
    case HYCOL_ERROR_CHECKSUM: return "HYCOL_ERROR_CHECKSUM";
    case HYCOL_ERROR_INPUT: return "HYCOL_ERROR_INPUT";
    case HYCOL_ERROR_NUMERIC: return "HYCOL_ERROR_NUMERIC";
    default: return std::to_string(code);
  }
}

template <std::size_t N, class From>
void copy_to(const From& from, float (&to)[N]) {
  for (std::size_t i = 0; i < N; ++i) to[i] = from[i];
}
template <std::size_t N, class From>
void copy_to(const From& from, int32_t (&to)[N]) {
  for (std::size_t i = 0; i < N; ++i) to[i] = from[i];
}

}  // namespace

// The C structs point into these vectors: built once, never resized after.
struct FirmwareModel::Storage {
  hycol_model_info info{};
  std::string name, version, hash;
  std::vector<std::string> joint_names, pair_names;
  std::vector<const char*> joint_name_ptrs, pair_name_ptrs;
  std::vector<hycol_capsule_pair> capsule_pairs;
  // float path
  FloatTables ft;
  std::vector<hycol_frame_f32> frames_f;
  std::vector<hycol_capsule_f32> capsules_f;
  std::vector<hycol_mlp_f32> networks_f;
  std::vector<hycol_joint_space_pair_f32> jsp_f;
  hycol_model_f32 model_f{};
  // fixed path
  FixedTables qt;
  std::vector<hycol_frame_q> frames_q;
  std::vector<hycol_capsule_q> capsules_q;
  std::vector<hycol_mlp_q> networks_q;
  std::vector<hycol_joint_space_pair_q> jsp_q;
  hycol_model_q model_q{};
};

FirmwareModel::FirmwareModel(const SafetyModelDescription& d, FirmwarePath path)
    : path_(path), storage_(std::make_unique<Storage>()) {
  Storage& s = *storage_;
  s.name = d.name;
  s.version = d.generator_version;
  s.hash = d.content_hash;
  s.info.name = s.name.c_str();
  s.info.generator_version = s.version.c_str();
  s.info.content_hash = s.hash.c_str();
  s.joint_names = d.joint_names;
  s.pair_names = d.pair_names();
  pair_names_ = s.pair_names;
  for (const auto& n : s.joint_names) s.joint_name_ptrs.push_back(n.c_str());
  for (const auto& n : s.pair_names) s.pair_name_ptrs.push_back(n.c_str());

  if (path == FirmwarePath::Float) {
    s.ft = float_tables(d);
    const FloatTables& t = s.ft;
    crc32_ = tables_crc32(t);
    s.info.crc32_f32 = crc32_;
    for (const auto& f : t.frames) {
      hycol_frame_f32 c{};
      c.parent = f.parent;
      c.joint = f.joint;
      copy_to(f.origin, c.origin);
      copy_to(f.a, c.a);
      copy_to(f.b, c.b);
      copy_to(f.c, c.c);
      copy_to(f.axis, c.axis);
      s.frames_f.push_back(c);
    }
    for (const auto& k : t.capsules) {
      hycol_capsule_f32 c{};
      c.frame = k.frame;
      copy_to(k.a, c.a);
      copy_to(k.b, c.b);
      c.radius = k.radius;
      s.capsules_f.push_back(c);
    }
    for (const auto& n : t.networks) {
      hycol_mlp_f32 c{};
      c.layer_count = static_cast<uint8_t>(n.sizes.size());
      for (std::size_t i = 0; i < n.sizes.size() && i < HYCOL_MLP_MAX_LAYERS; ++i) c.sizes[i] = n.sizes[i];
      c.parameters = n.parameters.data();
      s.networks_f.push_back(c);
    }
    for (const auto& p : t.joint_space_pairs) {
      hycol_joint_space_pair_f32 c{};
      c.network = p.network;
      c.joint_count = static_cast<uint8_t>(p.joints.size());
      for (std::size_t i = 0; i < p.joints.size() && i < HYCOL_MLP_MAX_JOINTS; ++i) {
        c.joints[i] = p.joints[i];
        c.signs[i] = p.signs[i];
      }
      c.offset = p.offset;
      s.jsp_f.push_back(c);
    }
    for (const auto& p : t.capsule_pairs) s.capsule_pairs.push_back({p[0], p[1]});
    hycol_model_f32& m = s.model_f;
    m.info = &s.info;
    m.joint_count = static_cast<uint8_t>(t.joint_names.size());
    m.frame_count = static_cast<uint8_t>(s.frames_f.size());
    m.capsule_count = static_cast<uint8_t>(s.capsules_f.size());
    m.capsule_pair_count = static_cast<uint8_t>(s.capsule_pairs.size());
    m.network_count = static_cast<uint8_t>(s.networks_f.size());
    m.joint_space_pair_count = static_cast<uint8_t>(s.jsp_f.size());
    m.joint_names = s.joint_name_ptrs.data();
    m.pair_names = s.pair_name_ptrs.data();
    m.frames = s.frames_f.data();
    m.capsules = s.capsules_f.data();
    m.capsule_pairs = s.capsule_pairs.data();
    m.networks = s.networks_f.data();
    m.joint_space_pairs = s.jsp_f.data();
    m.capsule_gains = {t.capsule_gains.d0, t.capsule_gains.ke, t.capsule_gains.kv};
    m.joint_space_gains = {t.joint_space_gains.d0, t.joint_space_gains.ke, t.joint_space_gains.kv};
    m.torque_limit = t.torque_limit.data();
    const int32_t rc = hycol_model_f32_check(&m);
    if (rc != HYCOL_OK)
      throw RuntimeFailure(d.config_path + ": the firmware refuses the float tables built from it: " + code_name(rc));
  } else {
    s.qt = fixed_tables(d);
    const FixedTables& t = s.qt;
    crc32_ = tables_crc32(t);
    s.info.crc32_q = crc32_;
    for (const auto& f : t.frames) {
      hycol_frame_q c{};
      c.parent = f.parent;
      c.joint = f.joint;
      copy_to(f.origin, c.origin);
      copy_to(f.a, c.a);
      copy_to(f.b, c.b);
      copy_to(f.c, c.c);
      copy_to(f.axis, c.axis);
      s.frames_q.push_back(c);
    }
    for (const auto& k : t.capsules) {
      hycol_capsule_q c{};
      c.frame = k.frame;
      copy_to(k.a, c.a);
      copy_to(k.b, c.b);
      c.radius = k.radius;
      s.capsules_q.push_back(c);
    }
    for (const auto& n : t.networks) {
      hycol_mlp_q c{};
      c.layer_count = static_cast<uint8_t>(n.sizes.size());
      for (std::size_t i = 0; i < n.sizes.size() && i < HYCOL_MLP_MAX_LAYERS; ++i) c.sizes[i] = n.sizes[i];
      for (std::size_t i = 0; i < n.weight_frac.size() && i + 1 < HYCOL_MLP_MAX_LAYERS; ++i) {
        c.weight_frac[i] = n.weight_frac[i];
        c.bias_frac[i] = n.bias_frac[i];
      }
      c.parameters = n.parameters.data();
      s.networks_q.push_back(c);
    }
    for (const auto& p : t.joint_space_pairs) {
      hycol_joint_space_pair_q c{};
      c.network = p.network;
      c.joint_count = static_cast<uint8_t>(p.joints.size());
      for (std::size_t i = 0; i < p.joints.size() && i < HYCOL_MLP_MAX_JOINTS; ++i) {
        c.joints[i] = p.joints[i];
        c.signs[i] = p.signs[i];
      }
      c.offset = p.offset;
      s.jsp_q.push_back(c);
    }
    for (const auto& p : t.capsule_pairs) s.capsule_pairs.push_back({p[0], p[1]});
    hycol_model_q& m = s.model_q;
    m.info = &s.info;
    m.joint_count = static_cast<uint8_t>(t.joint_names.size());
    m.frame_count = static_cast<uint8_t>(s.frames_q.size());
    m.capsule_count = static_cast<uint8_t>(s.capsules_q.size());
    m.capsule_pair_count = static_cast<uint8_t>(s.capsule_pairs.size());
    m.network_count = static_cast<uint8_t>(s.networks_q.size());
    m.joint_space_pair_count = static_cast<uint8_t>(s.jsp_q.size());
    m.joint_names = s.joint_name_ptrs.data();
    m.pair_names = s.pair_name_ptrs.data();
    m.origin_frac = t.origin_frac;
    m.capsule_frac = t.capsule_frac;
    m.offset_frac = t.offset_frac;
    m.torque_limit_frac = t.torque_limit_frac;
    m.frames = s.frames_q.data();
    m.capsules = s.capsules_q.data();
    m.capsule_pairs = s.capsule_pairs.data();
    m.networks = s.networks_q.data();
    m.joint_space_pairs = s.jsp_q.data();
    m.capsule_gains = {t.capsule_gains.d0, t.capsule_gains.ke, t.capsule_gains.kv,
                       t.capsule_gains.d0_frac, t.capsule_gains.ke_frac, t.capsule_gains.kv_frac};
    m.joint_space_gains = {t.joint_space_gains.d0, t.joint_space_gains.ke, t.joint_space_gains.kv,
                           t.joint_space_gains.d0_frac, t.joint_space_gains.ke_frac, t.joint_space_gains.kv_frac};
    m.torque_limit = t.torque_limit.data();
    const int32_t rc = hycol_model_q_check(&m);
    if (rc != HYCOL_OK)
      throw RuntimeFailure(d.config_path + ": the firmware refuses the fixed-point tables built from it: " +
                           code_name(rc));
  }
}

FirmwareModel::~FirmwareModel() = default;

struct FirmwareModel::Scratch::Impl {
  hycol_data_f32 f;
  hycol_data_q q;
};

FirmwareModel::Scratch::Scratch(const FirmwareModel& model) : impl_(std::make_unique<Impl>()) {
  (void)model;
  hycol_data_f32_init(&impl_->f);
  hycol_data_q_init(&impl_->q);
}
FirmwareModel::Scratch::~Scratch() = default;
FirmwareModel::Scratch::Scratch(Scratch&&) noexcept = default;

void FirmwareModel::distances(const double* q, Scratch& scratch, double* out) const {
  const Storage& s = *storage_;
  const std::size_t n = s.joint_names.size(), pairs = pair_names_.size();
  int32_t rc;
  if (path_ == FirmwarePath::Float) {
    float qf[HYCOL_MAX_JOINTS] = {}, vf[HYCOL_MAX_JOINTS] = {};
    for (std::size_t j = 0; j < n; ++j) qf[j] = static_cast<float>(q[j]);
    rc = hycol_evaluate_f32(&s.model_f, &scratch.impl_->f, qf, vf);
    if (rc == HYCOL_OK)
      for (std::size_t p = 0; p < pairs; ++p) out[p] = scratch.impl_->f.distance[p];
  } else {
    int32_t qq[HYCOL_MAX_JOINTS] = {}, vq[HYCOL_MAX_JOINTS] = {};
    for (std::size_t j = 0; j < n; ++j) qq[j] = to_fixed(q[j], HYCOL_Q_ANGLE_FRAC);
    rc = hycol_evaluate_q(&s.model_q, &scratch.impl_->q, qq, vq);
    if (rc == HYCOL_OK)
      for (std::size_t p = 0; p < pairs; ++p)
        out[p] = std::ldexp(static_cast<double>(scratch.impl_->q.distance[p]), -HYCOL_Q_DISTANCE_FRAC);
  }
  if (rc != HYCOL_OK) throw RuntimeFailure("the firmware model's evaluation failed: " + code_name(rc));
}

}  // namespace hycol
