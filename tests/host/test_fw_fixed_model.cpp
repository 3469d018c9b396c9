// The fixed-point model (firmware/src/model_q.c) against the float model
// (firmware/src/model_f32.c) on random configurations: distances, Jacobian
// rows, witness points and safety torques, with the bounds asserted and the
// measured maxima recorded (RecordProperty) and printed.
//
// Models: a hand-written two-leg model built here from double values (its
// float and fixed tables quantised like `hycol generate` does), always; and
// the generated models (generated/hookquad, generated/solo12) when their
// headers are on the include path (linked with hycol_model_<name>).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "hycol/capsule_distance.hpp"
#include "hycol/fixed_math.h"
#include "hycol/model.h"
#include "test_support.hpp"

#include "hycol/c_tables.hpp"
#include "hycol_model_hookquad.h"
#include "hycol_model_solo12.h"

namespace {

constexpr double kQ27 = 1.0 / (1 << 27);
constexpr double kQ20 = 1.0 / (1 << 20);
constexpr double kQ30 = 1.0 / (1 << 30);

// ------------------------------------------------------------ the hand model

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return r;
}

Mat3 rpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
               cy = std::cos(yaw), sy = std::sin(yaw);
  const Mat3 rx{1, 0, 0, 0, cr, -sr, 0, sr, cr}, ry{cp, 0, sp, 0, 1, 0, -sp, 0, cp}, rz{cy, -sy, 0, sy, cy, 0, 0, 0, 1};
  return multiply(rz, multiply(ry, rx));
}

struct FrameSpec {
  int parent, joint;
  Vec3 origin;
  Mat3 rotation;
  Vec3 axis;
};
struct CapsuleSpec {
  int frame;
  Vec3 a, b;
  double radius;
};
struct NetworkSpec {
  std::vector<int> sizes;
  std::vector<double> parameters;
};
struct JointSpaceSpec {
  int network;
  std::vector<int> joints, signs;
  double offset;
};
struct GainsSpec {
  double d0, ke, kv;
};
struct ModelSpec {
  std::vector<std::string> joint_names, pair_names;
  std::vector<FrameSpec> frames;
  std::vector<CapsuleSpec> capsules;
  std::vector<std::array<int, 2>> capsule_pairs;
  std::vector<NetworkSpec> networks;
  std::vector<JointSpaceSpec> joint_space_pairs;
  GainsSpec capsule_gains, joint_space_gains;
  std::vector<double> torque_limit;
};

// Two 3-joint legs (HAA about x, HFE and KFE about y) on a body capsule,
// joint frames slightly rotated so that no table is trivial; a foot sphere
// (a zero-length segment); a [4, 10, 10, 1] network on two joint-space
// pairs (the second mirrored) and a [6, 48, 18, 1] one on two more.
ModelSpec two_leg_spec() {
  ModelSpec s;
  s.joint_names = {"L_HAA", "L_HFE", "L_KFE", "R_HAA", "R_HFE", "R_KFE"};
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? 1 : -1;
    const int base = 3 * side;
    s.frames.push_back({255, base, {0.19, 0.09 * y, 0.01}, rpy(0.02 * y, 0.0, 0.03), {1, 0, 0}});
    s.frames.push_back({base, base + 1, {0.01, 0.04 * y, 0.0}, rpy(0.0, 0.1, 0.0), {0, 1, 0}});
    s.frames.push_back({base + 1, base + 2, {0.0, 0.02 * y, -0.16}, rpy(0.0, -0.05, 0.01), {0, 1, 0}});
  }
  s.capsules = {{255, {-0.2, 0.0, 0.0}, {0.2, 0.0, 0.0}, 0.05},     // 0 body
                {1, {0, 0.015, 0}, {0, 0.015, -0.158}, 0.025},       // 1 L upper
                {2, {0, 0.008, 0}, {0, 0.008, -0.16}, 0.016},        // 2 L lower
                {4, {0, -0.015, 0}, {0, -0.015, -0.158}, 0.025},     // 3 R upper
                {5, {0, -0.008, 0}, {0, -0.008, -0.16}, 0.016},      // 4 R lower
                {2, {0, 0.008, -0.17}, {0, 0.008, -0.17}, 0.02}};    // 5 L foot (a sphere)
  s.capsule_pairs = {{2, 4}, {1, 4}, {2, 3}, {1, 3}, {0, 2}, {0, 4}, {5, 4}, {5, 3}, {1, 2}, {0, 5}};
  for (const auto& p : s.capsule_pairs) s.pair_names.push_back("C" + std::to_string(p[0]) + "|C" + std::to_string(p[1]));
  // Weights N(0, 0.6) for the small network (as test_fw_mlp.cpp), N(0, 1/in) per
  // layer for the large one (as a trained network's scale: its torques are
  // not all saturated).
  std::mt19937_64 rng(4);
  for (const std::vector<int>& sizes : {std::vector<int>{4, 10, 10, 1}, std::vector<int>{6, 48, 18, 1}}) {
    NetworkSpec net;
    net.sizes = sizes;
    for (std::size_t l = 0; l + 1 < net.sizes.size(); ++l) {
      std::normal_distribution<double> g(0, sizes[0] == 4 ? 0.6 : 1 / std::sqrt(static_cast<double>(sizes[l])));
      for (int k = 0; k < net.sizes[l] * net.sizes[l + 1] + net.sizes[l + 1]; ++k) net.parameters.push_back(g(rng));
    }
    s.networks.push_back(net);
  }
  s.joint_space_pairs = {{0, {0, 1}, {1, 1}, 0.031},
                         {0, {3, 4}, {-1, 1}, -0.012},
                         {1, {0, 1, 2}, {1, 1, 1}, 0.05},
                         {1, {3, 4, 5}, {-1, 1, 1}, 0.05}};
  for (const char* name : {"L_UPPER|body", "R_UPPER|body", "L_LOWER|body", "R_LOWER|body"}) s.pair_names.push_back(name);
  s.capsule_gains = {0.02, 100.0, 1.0};
  s.joint_space_gains = {0.2, 2.0, 0.05};
  s.torque_limit = {2.5, 2.5, 3.0, 2.5, 2.5, 3.0};
  return s;
}

// The generator's format rule (host/src/c_tables.cpp): the largest frac <= 30
// with round(max |v| 2^frac) <= 2^31 - 1.
int format_of(const std::vector<double>& values) {
  double largest = 0;
  for (double v : values) largest = std::fmax(largest, std::fabs(v));
  for (int frac = 30; frac >= 0; --frac)
    if (std::round(std::ldexp(largest, frac)) <= 2147483647.0) return frac;
  return -1;
}
std::int32_t fixed(double v, int frac) { return static_cast<std::int32_t>(std::round(std::ldexp(v, frac))); }

// Both tables of a spec, and the storage they point into.
struct ModelPair {
  ModelPair() = default;
  ModelPair(const ModelPair&) = delete;  // the tables point into its own vectors
  ModelPair& operator=(const ModelPair&) = delete;
  std::vector<std::string> joint_name_storage, pair_name_storage;
  std::vector<const char*> joint_names, pair_names;
  std::vector<hycol_frame_f32> frames_f;
  std::vector<hycol_frame_q> frames_q;
  std::vector<hycol_capsule_f32> capsules_f;
  std::vector<hycol_capsule_q> capsules_q;
  std::vector<hycol_capsule_pair> capsule_pairs;
  std::vector<std::vector<float>> parameters_f;
  std::vector<std::vector<std::int32_t>> parameters_q;
  std::vector<hycol_mlp_f32> networks_f;
  std::vector<hycol_mlp_q> networks_q;
  std::vector<hycol_joint_space_pair_f32> joint_space_f;
  std::vector<hycol_joint_space_pair_q> joint_space_q;
  std::vector<float> torque_limit_f;
  std::vector<std::int32_t> torque_limit_q;
  hycol_model_info info{};
  hycol_model_f32 f{};
  hycol_model_q q{};
};

void build(const ModelSpec& s, ModelPair& m) {
  m.joint_name_storage = s.joint_names;
  m.pair_name_storage = s.pair_names;
  m.joint_names.clear();
  m.pair_names.clear();
  for (const auto& n : m.joint_name_storage) m.joint_names.push_back(n.c_str());
  for (const auto& n : m.pair_name_storage) m.pair_names.push_back(n.c_str());
  auto put3 = [](float* out, const Vec3& v) {
    for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[static_cast<std::size_t>(k)]);
  };
  // Formats, table by table (model.h).
  std::vector<double> origins, capsule_values, offsets, limits;
  for (const auto& f : s.frames) origins.insert(origins.end(), f.origin.begin(), f.origin.end());
  for (const auto& c : s.capsules) {
    capsule_values.insert(capsule_values.end(), c.a.begin(), c.a.end());
    capsule_values.insert(capsule_values.end(), c.b.begin(), c.b.end());
    capsule_values.push_back(c.radius);
  }
  for (const auto& p : s.joint_space_pairs) offsets.push_back(p.offset);
  const int origin_frac = format_of(origins), capsule_frac = format_of(capsule_values),
            offset_frac = format_of(offsets), limit_frac = format_of(s.torque_limit);
  m.q.origin_frac = static_cast<std::uint8_t>(origin_frac);
  m.q.capsule_frac = static_cast<std::uint8_t>(capsule_frac);
  m.q.offset_frac = static_cast<std::uint8_t>(offset_frac);
  m.q.torque_limit_frac = static_cast<std::uint8_t>(limit_frac);

  for (const auto& f : s.frames) {
    const Vec3& w = f.axis;
    const Mat3 k{0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0};
    const Mat3 a = f.rotation, b = multiply(a, k), c = multiply(a, multiply(k, k));
    hycol_frame_f32 ff{};
    hycol_frame_q fq{};
    ff.parent = fq.parent = static_cast<std::uint8_t>(f.parent);
    ff.joint = fq.joint = static_cast<std::uint8_t>(f.joint);
    put3(ff.origin, f.origin);
    put3(ff.axis, f.axis);
    for (int i = 0; i < 3; ++i) {
      fq.origin[i] = fixed(f.origin[static_cast<std::size_t>(i)], origin_frac);
      fq.axis[i] = fixed(f.axis[static_cast<std::size_t>(i)], 30);
    }
    for (std::size_t i = 0; i < 9; ++i) {
      ff.a[i] = static_cast<float>(a[i]);
      ff.b[i] = static_cast<float>(b[i]);
      ff.c[i] = static_cast<float>(c[i]);
      fq.a[i] = fixed(a[i], 30);
      fq.b[i] = fixed(b[i], 30);
      fq.c[i] = fixed(c[i], 30);
    }
    m.frames_f.push_back(ff);
    m.frames_q.push_back(fq);
  }
  for (const auto& c : s.capsules) {
    hycol_capsule_f32 cf{};
    hycol_capsule_q cq{};
    cf.frame = cq.frame = static_cast<std::uint8_t>(c.frame);
    put3(cf.a, c.a);
    put3(cf.b, c.b);
    cf.radius = static_cast<float>(c.radius);
    for (std::size_t k = 0; k < 3; ++k) {
      cq.a[k] = fixed(c.a[k], capsule_frac);
      cq.b[k] = fixed(c.b[k], capsule_frac);
    }
    cq.radius = fixed(c.radius, capsule_frac);
    m.capsules_f.push_back(cf);
    m.capsules_q.push_back(cq);
  }
  for (const auto& p : s.capsule_pairs)
    m.capsule_pairs.push_back({static_cast<std::uint8_t>(p[0]), static_cast<std::uint8_t>(p[1])});
  for (const auto& n : s.networks) {
    hycol_mlp_f32 nf{};
    hycol_mlp_q nq{};
    nf.layer_count = nq.layer_count = static_cast<std::uint8_t>(n.sizes.size());
    for (std::size_t l = 0; l < n.sizes.size(); ++l) nf.sizes[l] = nq.sizes[l] = static_cast<std::uint16_t>(n.sizes[l]);
    std::vector<float> pf;
    std::vector<std::int32_t> pq;
    std::size_t at = 0;
    for (std::size_t l = 0; l + 1 < n.sizes.size(); ++l) {
      const auto in = static_cast<std::size_t>(n.sizes[l]), out = static_cast<std::size_t>(n.sizes[l + 1]);
      for (int part = 0; part < 2; ++part) {
        const std::size_t count = part == 0 ? in * out : out;
        const std::vector<double> values(n.parameters.begin() + static_cast<std::ptrdiff_t>(at),
                                         n.parameters.begin() + static_cast<std::ptrdiff_t>(at + count));
        const int frac = format_of(values);
        (part == 0 ? nq.weight_frac : nq.bias_frac)[l] = static_cast<std::uint8_t>(frac);
        for (double v : values) {
          pf.push_back(static_cast<float>(v));
          pq.push_back(fixed(v, frac));
        }
        at += count;
      }
    }
    m.parameters_f.push_back(pf);
    m.parameters_q.push_back(pq);
    m.networks_f.push_back(nf);
    m.networks_q.push_back(nq);
  }
  for (std::size_t i = 0; i < m.networks_f.size(); ++i) {
    m.networks_f[i].parameters = m.parameters_f[i].data();
    m.networks_q[i].parameters = m.parameters_q[i].data();
  }
  for (const auto& p : s.joint_space_pairs) {
    hycol_joint_space_pair_f32 jf{};
    hycol_joint_space_pair_q jq{};
    jf.network = jq.network = static_cast<std::uint8_t>(p.network);
    jf.joint_count = jq.joint_count = static_cast<std::uint8_t>(p.joints.size());
    for (std::size_t k = 0; k < p.joints.size(); ++k) {
      jf.joints[k] = jq.joints[k] = static_cast<std::uint8_t>(p.joints[k]);
      jf.signs[k] = jq.signs[k] = static_cast<std::int8_t>(p.signs[k]);
    }
    jf.offset = static_cast<float>(p.offset);
    jq.offset = fixed(p.offset, offset_frac);
    m.joint_space_f.push_back(jf);
    m.joint_space_q.push_back(jq);
  }
  auto gains = [](const GainsSpec& g, hycol_gains_f32& gf, hycol_gains_q& gq) {
    gf = {static_cast<float>(g.d0), static_cast<float>(g.ke), static_cast<float>(g.kv)};
    const int d0 = format_of({g.d0}), ke = format_of({g.ke}), kv = format_of({g.kv});
    gq.d0 = fixed(g.d0, d0);
    gq.ke = fixed(g.ke, ke);
    gq.kv = fixed(g.kv, kv);
    gq.d0_frac = static_cast<std::uint8_t>(d0);
    gq.ke_frac = static_cast<std::uint8_t>(ke);
    gq.kv_frac = static_cast<std::uint8_t>(kv);
  };
  gains(s.capsule_gains, m.f.capsule_gains, m.q.capsule_gains);
  gains(s.joint_space_gains, m.f.joint_space_gains, m.q.joint_space_gains);
  for (double t : s.torque_limit) {
    m.torque_limit_f.push_back(static_cast<float>(t));
    m.torque_limit_q.push_back(fixed(t, limit_frac));
  }

  auto counts = [&](auto& model) {
    model.info = &m.info;
    model.joint_count = static_cast<std::uint8_t>(s.joint_names.size());
    model.frame_count = static_cast<std::uint8_t>(s.frames.size());
    model.capsule_count = static_cast<std::uint8_t>(s.capsules.size());
    model.capsule_pair_count = static_cast<std::uint8_t>(s.capsule_pairs.size());
    model.network_count = static_cast<std::uint8_t>(s.networks.size());
    model.joint_space_pair_count = static_cast<std::uint8_t>(s.joint_space_pairs.size());
    model.joint_names = m.joint_names.data();
    model.pair_names = m.pair_names.data();
    model.capsule_pairs = m.capsule_pairs.data();
  };
  counts(m.f);
  counts(m.q);
  m.f.frames = m.frames_f.data();
  m.q.frames = m.frames_q.data();
  m.f.capsules = m.capsules_f.data();
  m.q.capsules = m.capsules_q.data();
  m.f.networks = m.networks_f.data();
  m.q.networks = m.networks_q.data();
  m.f.joint_space_pairs = m.joint_space_f.data();
  m.q.joint_space_pairs = m.joint_space_q.data();
  m.f.torque_limit = m.torque_limit_f.data();
  m.q.torque_limit = m.torque_limit_q.data();
  m.info.name = "two_leg";
  m.info.generator_version = "test";
  m.info.content_hash = "0";
  m.info.crc32_f32 = hycol_model_f32_crc32(&m.f);
  m.info.crc32_q = hycol_model_q_crc32(&m.q);
}

// ------------------------------------------------------------ comparison

struct Worst {
  // fixed - float
  double capsule_distance = 0, joint_space_distance = 0, capsule_jacobian = 0, joint_space_jacobian = 0,
         witness = 0, torque = 0, torque_excess = 0;
  // fixed - double on the fixed path's own world capsules and frames
  double reference_distance = 0, reference_witness = 0, reference_jacobian = 0, reference_torque = 0,
         reference_torque_excess = 0;
  int samples = 0, active_mismatches = 0, compared_torques = 0, saturated_samples = 0, active_samples = 0,
      ill_conditioned_pairs = 0, ill_conditioned_torques = 0;
  long culled_q = 0, culled_f = 0;  // capsule pairs the broad phase culled, per path
};

constexpr double kCapsuleDistanceBound = 1e-3;      // m
constexpr double kJointSpaceDistanceBound = 2e-3;   // rad
// Witness points, Jacobian rows and torques of fixed and float are compared
// where the float path's closest points are well conditioned: segments
// apart (>= kCrossingSegments; below, the normal is the direction between
// two nearly equal points, eps scale / distance in float) and not nearly
// parallel (sin angle >= kNearParallel; below, the float closest points
// drift along the segments by up to eps / sin^2 of the segment length: 0.4 mm
// at sin 0.013 was seen). The fixed path's integer products are exact, so it
// is compared everywhere with double precision instead: the host
// capsule_distance on the fixed path's own world capsules, J in double from
// its frames, and the safety torque in double from them (joint-space pairs
// enter it with the float path's distance and gradient, within ~1e-6).
constexpr double kCrossingSegments = 1e-3;          // m
constexpr double kNearParallel = 0.1;
constexpr double kWitnessBound = 1e-4;              // m
constexpr double kCapsuleJacobianBound = 1e-4;      // m/rad
constexpr double kJointSpaceJacobianBound = 1e-4;   // rad/rad
// Fixed against double: witnesses and J where the segments are at least
// kReferenceCrossing apart (below, an endpoint case's normal is the direction
// of s2 - s1 from Q30 segment parameters, good to ~1.5e-10 m / distance;
// interior closest points use the exact common normal). The double torque
// is compared on every sample.
constexpr double kReferenceCrossing = 1e-4;         // m
constexpr double kReferenceDistanceBound = 1e-7;    // m
constexpr double kReferenceWitnessBound = 1e-5;     // m
constexpr double kReferenceJacobianBound = 5e-6;    // m/rad
// |tau_q - tau_ref| <= kTorqueAbsolute limit_j + kTorqueRelative |tau_ref|,
// tau_ref the float torque (well-conditioned samples) or the double one (all).
constexpr double kTorqueAbsolute = 1e-3, kTorqueRelative = 1e-3;
// A pair may be active in one path and not the other only this close to d0.
constexpr double kThresholdBand = 1e-5;

hycol::Capsule<double> world_capsule(const hycol_data_q& d, int index, double radius) {
  hycol::Capsule<double> c;
  for (int k = 0; k < 3; ++k) {
    c.a[k] = d.capsule_a[index][k] * kQ27;
    c.b[k] = d.capsule_b[index][k] * kQ27;
  }
  c.radius = radius;
  return c;
}

// J = n . sum over joints of (a_j x (p_b - o_j)) [b's frames] - (a_j x (p_a - o_j)) [a's frames], in double.
std::vector<double> reference_jacobian(const hycol_model_q& m, const hycol_data_q& d, int fa, int fb,
                                       const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, const Eigen::Vector3d& n) {
  std::vector<double> row(m.joint_count, 0.0);
  auto add = [&](int frame, const Eigen::Vector3d& p, double sign) {
    for (; frame != HYCOL_ROOT_FRAME; frame = m.frames[frame].parent) {
      Eigen::Vector3d axis, origin;
      for (int k = 0; k < 3; ++k) {
        axis[k] = d.frame_axis[frame][k] * kQ30;
        origin[k] = d.frame_p[frame][k] * kQ27;
      }
      row[m.frames[frame].joint] += sign * n.dot(axis.cross(p - origin));
    }
  };
  add(fb, pb, 1);
  add(fa, pa, -1);
  return row;
}

void compare(const hycol_model_f32& mf, const hycol_model_q& mq, int samples, std::uint64_t seed, Worst& w,
             bool full_int32_range = false) {
  static hycol_data_f32 df;
  static hycol_data_q dq;
  hycol_data_f32_init(&df);
  hycol_data_q_init(&dq);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-10, 10);
  std::uniform_int_distribution<std::int32_t> any(INT32_MIN, INT32_MAX);
  const int nq = mf.joint_count;
  const int capsule_pairs = mf.capsule_pair_count;
  const int pairs = capsule_pairs + mf.joint_space_pair_count;
  for (int t = 0; t < samples; ++t) {
    float qf[HYCOL_MAX_JOINTS], vf[HYCOL_MAX_JOINTS];
    std::int32_t qq[HYCOL_MAX_JOINTS], vq[HYCOL_MAX_JOINTS];
    for (int j = 0; j < nq; ++j) {
      if (full_int32_range) {
        qq[j] = any(rng);
        qf[j] = static_cast<float>(qq[j] * kQ27);
      } else {
        qf[j] = static_cast<float>(angle(rng));
        qq[j] = static_cast<std::int32_t>(std::lround(static_cast<double>(qf[j]) * (1 << 27)));
      }
      vf[j] = static_cast<float>(speed(rng));
      vq[j] = static_cast<std::int32_t>(std::lround(static_cast<double>(vf[j]) * (1 << 20)));
    }
    ASSERT_EQ(hycol_evaluate_f32(&mf, &df, qf, vf), HYCOL_OK);
    ASSERT_EQ(hycol_evaluate_q(&mq, &dq, qq, vq), HYCOL_OK);
    ++w.samples;
    bool torque_well_conditioned = true;
    // The double reference of every pair: distance and Jacobian row.
    std::vector<double> reference_d(static_cast<std::size_t>(pairs));
    std::vector<std::vector<double>> reference_j(static_cast<std::size_t>(pairs));
    for (int i = 0; i < pairs; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double e = std::fabs(dq.distance[ii] * kQ27 - static_cast<double>(df.distance[ii]));
      float row_f[HYCOL_MAX_JOINTS];
      std::int32_t row_q[HYCOL_MAX_JOINTS];
      ASSERT_EQ(hycol_pair_jacobian_f32(&mf, &df, static_cast<std::uint32_t>(i), row_f), HYCOL_OK);
      ASSERT_EQ(hycol_pair_jacobian_q(&mq, &dq, static_cast<std::uint32_t>(i), row_q), HYCOL_OK);
      double ej = 0;
      for (int j = 0; j < nq; ++j) ej = std::fmax(ej, std::fabs(row_q[j] * kQ27 - static_cast<double>(row_f[j])));
      if (i >= capsule_pairs) {
        // Joint-space pairs: the float path is the reference (its error is ~1e-7).
        reference_d[ii] = static_cast<double>(df.distance[ii]);
        reference_j[ii].assign(row_f, row_f + nq);
        w.joint_space_distance = std::fmax(w.joint_space_distance, e);
        w.joint_space_jacobian = std::fmax(w.joint_space_jacobian, ej);
        ASSERT_LE(e, kJointSpaceDistanceBound) << "pair " << i << " sample " << t;
        ASSERT_LE(ej, kJointSpaceJacobianBound) << "pair " << i << " sample " << t;
        continue;
      }
      // Against double precision on the fixed path's own world capsules.
      const hycol_capsule_pair& cp = mq.capsule_pairs[ii];
      const auto c1 = world_capsule(dq, cp.capsule_a, static_cast<double>(mf.capsules[cp.capsule_a].radius));
      const auto c2 = world_capsule(dq, cp.capsule_b, static_cast<double>(mf.capsules[cp.capsule_b].radius));
      const hycol::CapsuleDistance<double> ref = hycol::capsule_distance<double>(c1, c2);
      const Eigen::Vector3d d1 = c1.b - c1.a, d2 = c2.b - c2.a;
      const double sine = d1.norm() > 0 && d2.norm() > 0 ? d1.cross(d2).norm() / (d1.norm() * d2.norm()) : 1.0;
      const double segment_distance = (ref.s2 - ref.s1).norm();
      reference_d[ii] = ref.distance;
      reference_j[ii] = reference_jacobian(mq, dq, mq.capsules[cp.capsule_a].frame, mq.capsules[cp.capsule_b].frame,
                                           ref.p1, ref.p2, ref.normal);
      // The broad phase: a culled pair's distance is its bounding spheres',
      // below the exact one and above d0 (the Jacobian, computed on demand,
      // is compared below as any other); no witness points to compare.
      const bool culled = dq.culled[ii] != 0u || df.culled[ii] != 0u;
      const double d0 = static_cast<double>(mf.capsule_gains.d0);
      if (dq.culled[ii] != 0u) {
        ++w.culled_q;
        ASSERT_LE(dq.distance[ii] * kQ27, ref.distance + kReferenceDistanceBound) << "pair " << i << " sample " << t;
        ASSERT_GT(dq.distance[ii] * kQ27, d0) << "pair " << i << " sample " << t;
      }
      if (df.culled[ii] != 0u) {
        ++w.culled_f;
        ASSERT_LE(static_cast<double>(df.distance[ii]), ref.distance + kCapsuleDistanceBound) << "pair " << i << " sample " << t;
        ASSERT_GT(static_cast<double>(df.distance[ii]), d0) << "pair " << i << " sample " << t;
      }
      if (!culled) {
        w.capsule_distance = std::fmax(w.capsule_distance, e);
        ASSERT_LE(e, kCapsuleDistanceBound) << "pair " << i << " sample " << t;
        const double er = std::fabs(dq.distance[ii] * kQ27 - ref.distance);
        w.reference_distance = std::fmax(w.reference_distance, er);
        ASSERT_LE(er, kReferenceDistanceBound) << "pair " << i << " sample " << t;
      }
      if (segment_distance >= kReferenceCrossing) {
        double ew = 0, ejr = 0;
        for (int k = 0; k < 3 && dq.culled[ii] == 0u; ++k) {
          ew = std::fmax(ew, std::fabs(dq.witness_a[ii][k] * kQ27 - ref.p1[k]));
          ew = std::fmax(ew, std::fabs(dq.witness_b[ii][k] * kQ27 - ref.p2[k]));
        }
        for (int j = 0; j < nq; ++j)
          ejr = std::fmax(ejr, std::fabs(row_q[j] * kQ27 - reference_j[ii][static_cast<std::size_t>(j)]));
        w.reference_witness = std::fmax(w.reference_witness, ew);
        w.reference_jacobian = std::fmax(w.reference_jacobian, ejr);
        ASSERT_LE(ew, kReferenceWitnessBound) << "pair " << i << " sample " << t << " sin " << sine;
        ASSERT_LE(ejr, kReferenceJacobianBound) << "pair " << i << " sample " << t << " sin " << sine;
      }

      // Against float where its closest points are well conditioned.
      if (segment_distance < kCrossingSegments || sine < kNearParallel) {
        ++w.ill_conditioned_pairs;
        if (static_cast<double>(df.distance[ii]) < static_cast<double>(mf.capsule_gains.d0))
          torque_well_conditioned = false;
        continue;
      }
      double ew = 0;
      for (int k = 0; k < 3 && !culled; ++k) {
        ew = std::fmax(ew, std::fabs(dq.witness_a[ii][k] * kQ27 - static_cast<double>(df.witness_a[ii][k])));
        ew = std::fmax(ew, std::fabs(dq.witness_b[ii][k] * kQ27 - static_cast<double>(df.witness_b[ii][k])));
      }
      w.witness = std::fmax(w.witness, ew);
      w.capsule_jacobian = std::fmax(w.capsule_jacobian, ej);
      ASSERT_LE(ew, kWitnessBound) << "pair " << i << " sample " << t;
      ASSERT_LE(ej, kCapsuleJacobianBound) << "pair " << i << " sample " << t;
    }

    // The double safety torque over the fixed path's active pairs, with the
    // fixed path's inputs (q in the tables above, v exactly).
    std::vector<double> tau_ref(static_cast<std::size_t>(nq), 0.0);
    for (int k = 0; k < dq.active_count; ++k) {
      const int i = dq.active[k];
      const auto ii = static_cast<std::size_t>(i);
      const hycol_gains_f32& g = i < capsule_pairs ? mf.capsule_gains : mf.joint_space_gains;
      double rate = 0;
      for (int j = 0; j < nq; ++j) rate += reference_j[ii][static_cast<std::size_t>(j)] * vq[j] * kQ20;
      const double force = -static_cast<double>(g.ke) * (reference_d[ii] - static_cast<double>(g.d0)) -
                           static_cast<double>(g.kv) * rate;
      for (int j = 0; j < nq; ++j) tau_ref[static_cast<std::size_t>(j)] += reference_j[ii][static_cast<std::size_t>(j)] * force;
    }
    for (int j = 0; j < nq; ++j) {
      const double limit = static_cast<double>(mf.torque_limit[j]);
      const double tr = std::fmax(-limit, std::fmin(limit, tau_ref[static_cast<std::size_t>(j)]));
      const double tq = dq.tau[j] * kQ20;
      const double bound = kTorqueAbsolute * limit + kTorqueRelative * std::fabs(tr);
      w.reference_torque = std::fmax(w.reference_torque, std::fabs(tq - tr));
      w.reference_torque_excess = std::fmax(w.reference_torque_excess, std::fabs(tq - tr) / bound);
      ASSERT_LE(std::fabs(tq - tr), bound) << "joint " << j << " sample " << t << " (double reference)";
    }

    // The active sets agree, except for pairs within the band around d0.
    bool same_active = dq.active_count == df.active_count;
    for (int k = 0; same_active && k < df.active_count; ++k) same_active = dq.active[k] == df.active[k];
    if (!same_active) {
      ++w.active_mismatches;
      for (int i = 0; i < pairs; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        const double d0 = static_cast<double>(i < capsule_pairs ? mf.capsule_gains.d0 : mf.joint_space_gains.d0);
        const bool in_f = static_cast<double>(df.distance[ii]) < d0, in_q = dq.distance[ii] * kQ27 < d0;
        if (in_f != in_q) {
          ASSERT_LE(std::fabs(static_cast<double>(df.distance[ii]) - d0), kThresholdBand) << i;
        }
      }
      continue;
    }
    if (!torque_well_conditioned) {
      ++w.ill_conditioned_torques;
      continue;
    }
    if (df.active_count > 0) ++w.active_samples;
    if (df.saturated != 0) ++w.saturated_samples;
    ++w.compared_torques;
    for (int j = 0; j < nq; ++j) {
      const double tf = static_cast<double>(df.tau[j]), tq = dq.tau[j] * kQ20;
      const double limit = static_cast<double>(mf.torque_limit[j]);
      const double bound = kTorqueAbsolute * limit + kTorqueRelative * std::fabs(tf);
      w.torque = std::fmax(w.torque, std::fabs(tq - tf));
      w.torque_excess = std::fmax(w.torque_excess, std::fabs(tq - tf) / bound);
      ASSERT_LE(std::fabs(tq - tf), bound) << "joint " << j << " sample " << t;
      // Saturation bits agree unless tau is at the limit within the bound.
      if (std::fabs(std::fabs(tf) - limit) > bound) {
        ASSERT_EQ((dq.saturated >> j) & 1u, (df.saturated >> j) & 1u) << "joint " << j << " sample " << t;
      }
    }
  }
}

void report(const std::string& name, const Worst& w) {
  auto record = [&](const char* key, double v) { ::testing::Test::RecordProperty(name + "_" + key, hycol::test::sci(v)); };
  record("max_capsule_distance_error_m", w.capsule_distance);
  record("max_joint_space_distance_error_rad", w.joint_space_distance);
  record("max_capsule_jacobian_error", w.capsule_jacobian);
  record("max_joint_space_jacobian_error", w.joint_space_jacobian);
  record("max_witness_error_m", w.witness);
  record("max_torque_error_Nm", w.torque);
  record("max_reference_distance_error_m", w.reference_distance);
  record("max_reference_witness_error_m", w.reference_witness);
  record("max_reference_jacobian_error", w.reference_jacobian);
  record("max_reference_torque_error_Nm", w.reference_torque);
  std::printf(
      "%s, %d samples. fixed - float: capsule d %.3g m, joint-space d %.3g rad, capsule J %.3g m/rad, joint-space J "
      "%.3g, witness %.3g m, torque %.3g N m (%.3g of its bound) over %d samples (%d with an active pair, %d "
      "saturated); %d samples with different active sets (all within %.0e of d0); %d ill-conditioned capsule pairs "
      "(segments < %.0e m apart or sin < %.0e) and %d samples where one is active, left out of the float comparison of witnesses, "
      "J and torque. fixed - double: capsule d %.3g m, witness %.3g m, J %.3g m/rad, torque %.3g N m (%.3g of its "
      "bound); broad phase: %ld capsule pairs culled on the fixed path, %ld on the float path\n",
      name.c_str(), w.samples, w.capsule_distance, w.joint_space_distance, w.capsule_jacobian, w.joint_space_jacobian,
      w.witness, w.torque, w.torque_excess, w.compared_torques, w.active_samples, w.saturated_samples,
      w.active_mismatches, kThresholdBand, w.ill_conditioned_pairs, kCrossingSegments, kNearParallel, w.ill_conditioned_torques,
      w.reference_distance, w.reference_witness, w.reference_jacobian, w.reference_torque, w.reference_torque_excess,
      w.culled_q, w.culled_f);
}

class FwFixedHandModel : public ::testing::Test {
 protected:
  void SetUp() override { build(two_leg_spec(), pair_); }
  ModelPair pair_;
};

TEST_F(FwFixedHandModel, TablesPassTheirChecks) {
  EXPECT_EQ(hycol_model_f32_check(&pair_.f), HYCOL_OK);
  EXPECT_EQ(hycol_model_q_check(&pair_.q), HYCOL_OK);
}

TEST_F(FwFixedHandModel, FixedMatchesFloatOnRandomConfigurations) {
  Worst w;
  compare(pair_.f, pair_.q, 100000, 1, w);
  report("two_leg", w);
  EXPECT_GT(w.active_samples, 10000);  // the torque path is exercised
  EXPECT_GT(w.saturated_samples, 100);
  EXPECT_LE(w.active_mismatches, 10);
}

TEST_F(FwFixedHandModel, FixedMatchesFloatOverTheWholeQ27Range) {
  Worst w;
  compare(pair_.f, pair_.q, 20000, 2, w, true);  // q anywhere in [-16, 16) rad
  report("two_leg_q27_range", w);
}

TEST_F(FwFixedHandModel, ExtremeAnglesAndNoVelocity) {
  static hycol_data_q d;
  hycol_data_q_init(&d);
  std::int32_t q[6], v[6] = {0, 0, 0, 0, 0, 0};
  for (std::int32_t a : {INT32_MIN, INT32_MAX, 0, -1}) {
    for (auto& x : q) x = a;
    ASSERT_EQ(hycol_evaluate_q(&pair_.q, &d, q, nullptr), HYCOL_OK);
    std::int32_t tau_null[6];
    std::memcpy(tau_null, d.tau, sizeof tau_null);
    ASSERT_EQ(hycol_evaluate_q(&pair_.q, &d, q, v), HYCOL_OK);
    EXPECT_EQ(std::memcmp(tau_null, d.tau, sizeof tau_null), 0) << a;  // v = 0 is no damping
    for (int j = 0; j < 6; ++j)
      EXPECT_LE(std::fabs(d.tau[j] * kQ20), std::ldexp(pair_.q.torque_limit[j], -pair_.q.torque_limit_frac) + 1e-6);
  }
}

TEST_F(FwFixedHandModel, CapsuleJacobianMatchesFiniteDifferencesOfTheFixedDistances) {
  // Independent of both the float path and the double reference: central
  // differences of the fixed distances, h = 1e-3 rad, where the distance is
  // smooth at that scale (one-sided differences within 1e-3 of each other:
  // no clamping of a segment parameter, no contact-scale curvature between).
  // The threshold d0 at 16 m puts every pair within the broad phase's reach:
  // every distance exact, none a bounding spheres' bound.
  hycol_model_q exact = pair_.q;
  exact.capsule_gains.d0 = INT32_MAX;
  exact.capsule_gains.d0_frac = HYCOL_Q_DISTANCE_FRAC;
  static hycol_data_q d;
  hycol_data_q_init(&d);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const int pairs = pair_.q.capsule_pair_count, nq = pair_.q.joint_count;
  const std::int32_t h = 134218;  // 1e-3 rad in Q27
  double worst = 0;
  int compared = 0;
  for (int t = 0; t < 2000; ++t) {
    std::int32_t q[6];
    for (auto& x : q) x = static_cast<std::int32_t>(std::lround(angle(rng) * (1 << 27)));
    ASSERT_EQ(hycol_evaluate_q(&exact, &d, q, nullptr), HYCOL_OK);
    std::vector<std::array<std::int32_t, 6>> rows(static_cast<std::size_t>(pairs));
    const std::vector<std::int32_t> centre(d.distance, d.distance + pairs);
    for (int i = 0; i < pairs; ++i)
      ASSERT_EQ(hycol_pair_jacobian_q(&exact, &d, static_cast<std::uint32_t>(i), rows[static_cast<std::size_t>(i)].data()),
                HYCOL_OK);
    for (int j = 0; j < nq; ++j) {
      std::int32_t qp[6], qm[6];
      std::memcpy(qp, q, sizeof q);
      std::memcpy(qm, q, sizeof q);
      qp[j] += h;
      qm[j] -= h;
      ASSERT_EQ(hycol_evaluate_q(&exact, &d, qp, nullptr), HYCOL_OK);
      const std::vector<std::int32_t> plus(d.distance, d.distance + pairs);
      ASSERT_EQ(hycol_evaluate_q(&exact, &d, qm, nullptr), HYCOL_OK);
      for (int i = 0; i < pairs; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        const double forward = (plus[ii] - centre[ii]) / static_cast<double>(h);
        const double backward = (centre[ii] - d.distance[ii]) / static_cast<double>(h);
        if (std::fabs(forward - backward) > 1e-3) continue;
        worst = std::fmax(worst, std::fabs((forward + backward) / 2 - rows[ii][static_cast<std::size_t>(j)] * kQ27));
        ++compared;
      }
    }
  }
  RecordProperty("max_jacobian_vs_finite_difference", hycol::test::sci(worst));
  std::printf("capsule J (fixed) vs central differences of the fixed distances: max %.3g m/rad over %d entries\n",
              worst, compared);
  EXPECT_GT(compared, 50000);
  EXPECT_LE(worst, 1e-4);
}

TEST_F(FwFixedHandModel, ErrorsAreCountedAndLeaveSafeOutputs) {
  static hycol_data_q d;
  hycol_data_q_init(&d);
  std::int32_t q[6] = {0, 1 << 27, -(1 << 27), 0, 1 << 26, 1 << 27}, v[6] = {0, 0, 0, 0, 0, 0};
  // A configuration with some torque, then errors.
  q[0] = static_cast<std::int32_t>(0.9 * (1 << 27));
  q[3] = static_cast<std::int32_t>(-0.9 * (1 << 27));
  ASSERT_EQ(hycol_evaluate_q(&pair_.q, &d, q, v), HYCOL_OK);
  std::vector<std::int32_t> distances(d.distance, d.distance + HYCOL_MAX_PAIRS);
  EXPECT_EQ(hycol_evaluate_q(nullptr, &d, q, v), HYCOL_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_evaluate_q(&pair_.q, &d, nullptr, v), HYCOL_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_evaluate_q(&pair_.q, nullptr, q, v), HYCOL_ERROR_ARGUMENT);
  v[2] = 1000 * (1 << 20) + 1;  // beyond HYCOL_MAX_ABS_V
  EXPECT_EQ(hycol_evaluate_q(&pair_.q, &d, q, v), HYCOL_ERROR_INPUT);
  v[2] = -1000 * (1 << 20);
  EXPECT_EQ(hycol_evaluate_q(&pair_.q, &d, q, v), HYCOL_OK);
  v[2] = INT32_MIN;
  EXPECT_EQ(hycol_evaluate_q(&pair_.q, &d, q, v), HYCOL_ERROR_INPUT);
  v[2] = 0;
  hycol_model_q bad = pair_.q;
  bad.joint_count = HYCOL_MAX_JOINTS + 1;
  EXPECT_EQ(hycol_evaluate_q(&bad, &d, q, v), HYCOL_ERROR_MODEL);
  bad = pair_.q;
  hycol_joint_space_pair_q js[4] = {pair_.q.joint_space_pairs[0], pair_.q.joint_space_pairs[1],
                                    pair_.q.joint_space_pairs[2], pair_.q.joint_space_pairs[3]};
  js[1].joint_count = 3;  // its network has 2 inputs
  bad.joint_space_pairs = js;
  EXPECT_EQ(hycol_evaluate_q(&bad, &d, q, v), HYCOL_ERROR_MODEL);
  EXPECT_EQ(d.faults[-HYCOL_ERROR_ARGUMENT], 2u);  // the null data is not counted anywhere
  EXPECT_EQ(d.faults[-HYCOL_ERROR_INPUT], 2u);
  EXPECT_EQ(d.faults[-HYCOL_ERROR_MODEL], 2u);
  EXPECT_EQ(d.active_count, 0u);
  EXPECT_EQ(d.saturated, 0u);
  for (std::int32_t t : d.tau) EXPECT_EQ(t, 0);
  // Distances are those of the last successful evaluation (same q).
  EXPECT_EQ(std::vector<std::int32_t>(d.distance, d.distance + HYCOL_MAX_PAIRS), distances);
  std::int32_t row[6];
  EXPECT_EQ(hycol_pair_jacobian_q(&pair_.q, &d, 14, row), HYCOL_ERROR_ARGUMENT);  // 10 + 4 pairs
  EXPECT_EQ(hycol_pair_jacobian_q(&pair_.q, &d, 13, row), HYCOL_OK);
  EXPECT_EQ(hycol_pair_jacobian_q(&pair_.q, &d, 0, nullptr), HYCOL_ERROR_ARGUMENT);
}

TEST_F(FwFixedHandModel, CheckRejectsInconsistentTables) {
  auto expect = [&](auto&& mutate, std::int32_t code, const char* what) {
    ModelPair copy;
    build(two_leg_spec(), copy);
    mutate(copy);
    EXPECT_EQ(hycol_model_q_check(&copy.q), code) << what;
  };
  EXPECT_EQ(hycol_model_q_check(nullptr), HYCOL_ERROR_ARGUMENT);
  expect([](ModelPair& m) { m.q.info = nullptr; }, HYCOL_ERROR_ARGUMENT, "no info");
  expect([](ModelPair& m) { m.q.frame_count = HYCOL_MAX_FRAMES + 1; }, HYCOL_ERROR_MODEL, "frame count");
  expect([](ModelPair& m) { m.q.joint_count = 0; }, HYCOL_ERROR_MODEL, "no joints");
  expect([](ModelPair& m) { m.frames_q[1].parent = 2; }, HYCOL_ERROR_MODEL, "parent after child");
  expect([](ModelPair& m) { m.frames_q[1].joint = 6; }, HYCOL_ERROR_MODEL, "joint index");
  expect([](ModelPair& m) { m.capsules_q[1].frame = 6; }, HYCOL_ERROR_MODEL, "capsule frame");
  expect([](ModelPair& m) { m.capsules_q[1].radius = -1; }, HYCOL_ERROR_MODEL, "negative radius");
  expect([](ModelPair& m) { m.capsule_pairs[0].capsule_b = 6; }, HYCOL_ERROR_MODEL, "capsule index");
  expect([](ModelPair& m) { m.networks_q[0].sizes[3] = 2; }, HYCOL_ERROR_MODEL, "two outputs");
  expect([](ModelPair& m) { m.networks_q[0].weight_frac[1] = 40; }, HYCOL_ERROR_MODEL, "weight format");
  expect([](ModelPair& m) { m.q.origin_frac = 32; }, HYCOL_ERROR_MODEL, "origin format");
  expect([](ModelPair& m) { m.joint_space_q[1].signs[0] = 0; }, HYCOL_ERROR_MODEL, "sign");
  expect([](ModelPair& m) { m.joint_space_q[1].joints[1] = 9; }, HYCOL_ERROR_MODEL, "joint-space joint");
  expect([](ModelPair& m) { m.joint_space_q[0].network = 2; }, HYCOL_ERROR_MODEL, "network index");
  expect([](ModelPair& m) { m.joint_space_q[0].network = 1; }, HYCOL_ERROR_MODEL, "network of 3 joints on a pair of 2");
  expect([](ModelPair& m) { m.q.joint_space_gains.kv = -1; }, HYCOL_ERROR_MODEL, "negative gain");
  expect([](ModelPair& m) { m.torque_limit_q[3] = 0; }, HYCOL_ERROR_MODEL, "zero torque limit");
  expect([](ModelPair& m) { m.q.pair_names = nullptr; }, HYCOL_ERROR_MODEL, "no pair names");
  // Deeper than HYCOL_MAX_DEPTH: a chain of 9 frames.
  expect(
      [](ModelPair& m) {
        m.frames_q.resize(9, m.frames_q[1]);
        for (std::size_t i = 0; i < 9; ++i) m.frames_q[i].parent = i == 0 ? 255 : static_cast<std::uint8_t>(i - 1);
        m.q.frames = m.frames_q.data();
        m.q.frame_count = 9;
      },
      HYCOL_ERROR_MODEL, "depth");
  // One bit of one weight, one byte of one name: the CRC.
  expect([](ModelPair& m) { m.parameters_q[0][17] ^= 1; }, HYCOL_ERROR_CHECKSUM, "weight bit");
  expect([](ModelPair& m) { m.q.capsule_gains.d0_frac ^= 1; }, HYCOL_ERROR_CHECKSUM, "gain format");
  std::string renamed = "C2|C4x";
  expect([&](ModelPair& m) { m.pair_names[0] = renamed.c_str(); }, HYCOL_ERROR_CHECKSUM, "pair name");
}

// The CRC is the generator's: hycol::canonical_bytes of the same fixed tables.
TEST_F(FwFixedHandModel, CrcIsTheGeneratorsCanonicalSerialisation) {
  const hycol_model_q& m = pair_.q;
  hycol::FixedTables t;
  for (int j = 0; j < m.joint_count; ++j) t.joint_names.emplace_back(m.joint_names[j]);
  for (int i = 0; i < m.capsule_pair_count + m.joint_space_pair_count; ++i) t.pair_names.emplace_back(m.pair_names[i]);
  t.origin_frac = m.origin_frac;
  t.capsule_frac = m.capsule_frac;
  t.offset_frac = m.offset_frac;
  t.torque_limit_frac = m.torque_limit_frac;
  for (int i = 0; i < m.frame_count; ++i) {
    hycol::FixedTables::Frame f;
    f.parent = m.frames[i].parent;
    f.joint = m.frames[i].joint;
    std::copy(m.frames[i].origin, m.frames[i].origin + 3, f.origin.begin());
    std::copy(m.frames[i].a, m.frames[i].a + 9, f.a.begin());
    std::copy(m.frames[i].b, m.frames[i].b + 9, f.b.begin());
    std::copy(m.frames[i].c, m.frames[i].c + 9, f.c.begin());
    std::copy(m.frames[i].axis, m.frames[i].axis + 3, f.axis.begin());
    t.frames.push_back(f);
  }
  for (int i = 0; i < m.capsule_count; ++i) {
    hycol::FixedTables::Capsule c;
    c.frame = m.capsules[i].frame;
    std::copy(m.capsules[i].a, m.capsules[i].a + 3, c.a.begin());
    std::copy(m.capsules[i].b, m.capsules[i].b + 3, c.b.begin());
    c.radius = m.capsules[i].radius;
    t.capsules.push_back(c);
  }
  for (int i = 0; i < m.capsule_pair_count; ++i) t.capsule_pairs.push_back({m.capsule_pairs[i].capsule_a, m.capsule_pairs[i].capsule_b});
  for (int i = 0; i < m.network_count; ++i) {
    hycol::FixedTables::Network n;
    const hycol_mlp_q& net = m.networks[i];
    n.sizes.assign(net.sizes, net.sizes + net.layer_count);
    n.weight_frac.assign(net.weight_frac, net.weight_frac + net.layer_count - 1);
    n.bias_frac.assign(net.bias_frac, net.bias_frac + net.layer_count - 1);
    n.parameters = pair_.parameters_q[static_cast<std::size_t>(i)];
    t.networks.push_back(n);
  }
  for (int i = 0; i < m.joint_space_pair_count; ++i) {
    const hycol_joint_space_pair_q& p = m.joint_space_pairs[i];
    hycol::FixedTables::JointSpacePair o;
    o.network = p.network;
    o.joints.assign(p.joints, p.joints + p.joint_count);
    o.signs.assign(p.signs, p.signs + p.joint_count);
    o.offset = p.offset;
    t.joint_space_pairs.push_back(o);
  }
  auto gains = [](const hycol_gains_q& g) {
    hycol::FixedTables::Gains o;
    o.d0 = g.d0;
    o.ke = g.ke;
    o.kv = g.kv;
    o.d0_frac = g.d0_frac;
    o.ke_frac = g.ke_frac;
    o.kv_frac = g.kv_frac;
    return o;
  };
  t.capsule_gains = gains(m.capsule_gains);
  t.joint_space_gains = gains(m.joint_space_gains);
  t.torque_limit.assign(m.torque_limit, m.torque_limit + m.joint_count);
  EXPECT_EQ(hycol_model_q_crc32(&m), hycol::tables_crc32(t));
}

// ------------------------------------------------------------ generated models

[[maybe_unused]] void compare_generated(const char* name, const hycol_model_f32& f, const hycol_model_q& q) {
  ASSERT_EQ(hycol_model_f32_check(&f), HYCOL_OK) << name;
  ASSERT_EQ(hycol_model_q_check(&q), HYCOL_OK) << name;
  Worst w;
  compare(f, q, 100000, 3, w);
  report(name, w);
}

TEST(FwFixedGeneratedModels, HookquadFixedMatchesFloat) { compare_generated("hookquad", hycol_hookquad_f32, hycol_hookquad_q); }
TEST(FwFixedGeneratedModels, Solo12FixedMatchesFloat) { compare_generated("solo12", hycol_solo12_f32, hycol_solo12_q); }

}  // namespace

// The fixed-point clearance (Q30) and direction: the same rule as the float
// model's (FwModelFloat.ClearanceIsTheClosestActivePairOfEachJoint), from
// the fixed distances, active list and hycol_pair_jacobian_q; and, on the
// configurations where both see the same active pairs, the float model's
// direction and its clearance within 1e-4 (measured: 6.3e-6 on 2,000
// configurations; a joint involved in one model's row and not the other's,
// the case of HYCOL_CLEARANCE_MIN_JACOBIAN, would differ by up to 1). The gateway built for boards without an FPU scales the
// host's stiffness by it (docs/gateway.md).
TEST(FwFixedGeneratedModels, ClearanceIsTheClosestActivePairOfEachJoint) {
  const hycol_model_q& m = hycol_hookquad_q;
  const hycol_model_f32& f = hycol_hookquad_f32;
  auto data = std::make_unique<hycol_data_q>();
  auto reference = std::make_unique<hycol_data_f32>();
  hycol_data_q_init(data.get());
  hycol_data_f32_init(reference.get());
  for (int j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    EXPECT_EQ(data->clearance[j], 1 << 30) << "before any evaluation";
    EXPECT_EQ(data->away[j], 0);
  }
  const int32_t d0[2] = {hycol_rescale_sat_s32(m.capsule_gains.d0, m.capsule_gains.d0_frac, HYCOL_Q_DISTANCE_FRAC),
                         hycol_rescale_sat_s32(m.joint_space_gains.d0, m.joint_space_gains.d0_frac, HYCOL_Q_DISTANCE_FRAC)};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> angle(-3.1f, 3.1f);
  std::vector<float> qf(m.joint_count);
  std::vector<int32_t> q(m.joint_count), v(m.joint_count, 0), row(HYCOL_MAX_JOINTS);
  int partly = 0, compared = 0;
  double worst = 0.0;
  for (int s = 0; s < 2000; ++s) {
    for (std::size_t j = 0; j < qf.size(); ++j) {
      qf[j] = angle(rng);
      q[j] = static_cast<int32_t>(std::lround(static_cast<double>(qf[j]) / kQ27));
    }
    ASSERT_EQ(hycol_evaluate_q(&m, data.get(), q.data(), v.data()), HYCOL_OK);
    std::vector<int32_t> expected(m.joint_count, 1 << 30);
    std::vector<int8_t> away(m.joint_count, 0);
    for (int a = 0; a < data->active_count; ++a) {
      const uint32_t pair = data->active[a];
      const int32_t pair_d0 = d0[pair < m.capsule_pair_count ? 0 : 1];
      const int32_t d = data->distance[pair];
      const int32_t share = pair_d0 <= 0 || d <= 0 ? 0
                            : d >= pair_d0         ? (1 << 30)
                                                   : static_cast<int32_t>((static_cast<int64_t>(d) << 30) / pair_d0);
      ASSERT_EQ(hycol_pair_jacobian_q(&m, data.get(), pair, row.data()), HYCOL_OK);
      for (std::size_t j = 0; j < m.joint_count; ++j)
        if (std::abs(row[j] * kQ27) > HYCOL_CLEARANCE_MIN_JACOBIAN && share < expected[j]) {
          expected[j] = share;
          away[j] = row[j] > 0 ? 1 : -1;
        }
    }
    for (int j = 0; j < m.joint_count; ++j) {
      EXPECT_EQ(data->clearance[j], expected[static_cast<std::size_t>(j)]) << "sample " << s << " joint " << j;
      EXPECT_EQ(data->away[j], away[static_cast<std::size_t>(j)]) << "sample " << s << " joint " << j;
      partly += data->clearance[j] > 0 && data->clearance[j] < (1 << 30);
    }
    ASSERT_EQ(hycol_evaluate_f32(&f, reference.get(), qf.data(), nullptr), HYCOL_OK);
    if (reference->active_count != data->active_count ||
        !std::equal(data->active, data->active + data->active_count, reference->active))
      continue;
    ++compared;
    for (int j = 0; j < m.joint_count; ++j) {
      worst = std::max(worst, std::abs(data->clearance[j] * kQ30 - static_cast<double>(reference->clearance[j])));
      EXPECT_EQ(data->away[j], static_cast<int8_t>(reference->away[j])) << "sample " << s << " joint " << j;
    }
  }
  EXPECT_GT(partly, 100) << "few joints between contact and activation: the test exercises little";
  EXPECT_GT(compared, 1500);
  EXPECT_LT(worst, 1e-4) << "the fixed clearance strays from the float one";
  RecordProperty("clearance_max_abs_error_vs_float", hycol::test::sci(worst));
  q[3] = INT32_MIN;  // valid angle; an invalid velocity instead
  v[3] = INT32_MAX;
  ASSERT_NE(hycol_evaluate_q(&m, data.get(), q.data(), v.data()), HYCOL_OK);
  for (int j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    EXPECT_EQ(data->clearance[j], 0) << "after an error";
    EXPECT_EQ(data->away[j], 0);
  }
}
