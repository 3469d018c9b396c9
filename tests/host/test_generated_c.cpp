// The committed generated models (generated/<name>/, cmake/HycolGenerated.cmake)
// compiled with the firmware's flags and linked with the firmware library:
// the C tables hold exactly the host's tables (their canonical serialisation
// gives the generated CRC-32), the firmware's check accepts them and its CRC
// equals the generated one, and one flipped parameter is a checksum error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "hycol/c_tables.hpp"
#include "hycol_model_hookquad.h"
#include "hycol_model_solo12.h"

namespace {

struct Generated {
  const char* name;
  const hycol_model_info* info;
  const hycol_model_f32* f32;
  const hycol_model_q* q;
  unsigned joints, pairs, capsule_pairs, joint_space_pairs;  // the header's #defines
};

const Generated kModels[] = {
    {"hookquad", &hycol_hookquad_info, &hycol_hookquad_f32, &hycol_hookquad_q, HYCOL_HOOKQUAD_JOINT_COUNT,
     HYCOL_HOOKQUAD_PAIR_COUNT, HYCOL_HOOKQUAD_CAPSULE_PAIR_COUNT, HYCOL_HOOKQUAD_JOINT_SPACE_PAIR_COUNT},
    {"solo12", &hycol_solo12_info, &hycol_solo12_f32, &hycol_solo12_q, HYCOL_SOLO12_JOINT_COUNT, HYCOL_SOLO12_PAIR_COUNT,
     HYCOL_SOLO12_CAPSULE_PAIR_COUNT, HYCOL_SOLO12_JOINT_SPACE_PAIR_COUNT},
};

template <class Number, std::size_t N>
std::array<Number, N> array_of(const Number (&v)[N]) {
  std::array<Number, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
  return out;
}

// The C structs read back into the host's table type.
template <class Tables, class Model, class Mlp, class Count>
Tables read_back(const Model& m, Count parameter_count) {
  Tables t;
  for (unsigned i = 0; i < m.joint_count; ++i) t.joint_names.push_back(m.joint_names[i]);
  for (unsigned i = 0; i < unsigned(m.capsule_pair_count) + m.joint_space_pair_count; ++i) t.pair_names.push_back(m.pair_names[i]);
  for (unsigned i = 0; i < m.frame_count; ++i) {
    const auto& f = m.frames[i];
    t.frames.push_back({f.parent, f.joint, array_of(f.origin), array_of(f.a), array_of(f.b), array_of(f.c), array_of(f.axis)});
  }
  for (unsigned i = 0; i < m.capsule_count; ++i) {
    const auto& c = m.capsules[i];
    t.capsules.push_back({c.frame, array_of(c.a), array_of(c.b), c.radius});
  }
  for (unsigned i = 0; i < m.capsule_pair_count; ++i)
    t.capsule_pairs.push_back({m.capsule_pairs[i].capsule_a, m.capsule_pairs[i].capsule_b});
  for (unsigned i = 0; i < m.network_count; ++i) {
    const Mlp& n = m.networks[i];
    typename Tables::Network o;
    o.sizes.assign(n.sizes, n.sizes + n.layer_count);
    parameter_count(n, o);
    t.networks.push_back(o);
  }
  for (unsigned i = 0; i < m.joint_space_pair_count; ++i) {
    const auto& p = m.joint_space_pairs[i];
    t.joint_space_pairs.push_back({p.network, std::vector<std::uint8_t>(p.joints, p.joints + p.joint_count),
                                   std::vector<std::int8_t>(p.signs, p.signs + p.joint_count), p.offset});
  }
  t.torque_limit.assign(m.torque_limit, m.torque_limit + m.joint_count);
  return t;
}

std::size_t parameters_of(const std::vector<std::uint16_t>& sizes) {
  std::size_t n = 0;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) n += std::size_t(sizes[l]) * sizes[l + 1] + sizes[l + 1];
  return n;
}

hycol::FloatTables host_tables(const hycol_model_f32& m) {
  auto t = read_back<hycol::FloatTables, hycol_model_f32, hycol_mlp_f32>(m, [](const hycol_mlp_f32& n, hycol::FloatTables::Network& o) {
    o.weight_frac.assign(o.sizes.size() - 1, 0);
    o.bias_frac.assign(o.sizes.size() - 1, 0);
    o.parameters.assign(n.parameters, n.parameters + parameters_of(o.sizes));
  });
  t.capsule_gains = {m.capsule_gains.d0, m.capsule_gains.ke, m.capsule_gains.kv, 0, 0, 0};
  t.joint_space_gains = {m.joint_space_gains.d0, m.joint_space_gains.ke, m.joint_space_gains.kv, 0, 0, 0};
  return t;
}

hycol::FixedTables host_tables(const hycol_model_q& m) {
  auto t = read_back<hycol::FixedTables, hycol_model_q, hycol_mlp_q>(m, [](const hycol_mlp_q& n, hycol::FixedTables::Network& o) {
    o.weight_frac.assign(n.weight_frac, n.weight_frac + o.sizes.size() - 1);
    o.bias_frac.assign(n.bias_frac, n.bias_frac + o.sizes.size() - 1);
    o.parameters.assign(n.parameters, n.parameters + parameters_of(o.sizes));
  });
  t.origin_frac = m.origin_frac;
  t.capsule_frac = m.capsule_frac;
  t.offset_frac = m.offset_frac;
  t.torque_limit_frac = m.torque_limit_frac;
  auto gains = [](const hycol_gains_q& g) {
    return hycol::FixedTables::Gains{g.d0, g.ke, g.kv, g.d0_frac, g.ke_frac, g.kv_frac};
  };
  t.capsule_gains = gains(m.capsule_gains);
  t.joint_space_gains = gains(m.joint_space_gains);
  return t;
}

TEST(GeneratedC, HeaderCountsAndInfo) {
  for (const Generated& g : kModels) {
    SCOPED_TRACE(g.name);
    EXPECT_STREQ(g.info->name, g.name);
    EXPECT_STREQ(g.info->generator_version, "hycol " HYCOL_VERSION);
    EXPECT_EQ(std::strlen(g.info->content_hash), 16u);
    EXPECT_EQ(g.f32->info, g.info);
    EXPECT_EQ(g.q->info, g.info);
    EXPECT_EQ(g.joints, g.f32->joint_count);
    EXPECT_EQ(g.capsule_pairs, g.f32->capsule_pair_count);
    EXPECT_EQ(g.joint_space_pairs, g.f32->joint_space_pair_count);
    EXPECT_EQ(g.pairs, g.capsule_pairs + g.joint_space_pairs);
    EXPECT_EQ(g.q->joint_count, g.f32->joint_count);
    EXPECT_EQ(g.q->frame_count, g.f32->frame_count);
    EXPECT_EQ(g.q->network_count, g.f32->network_count);
  }
}

// The generated CRCs are the host's over the values the C files hold: the
// printed floats read back as the host's floats, the integers as its integers.
TEST(GeneratedC, TablesHoldTheHostValues) {
  for (const Generated& g : kModels) {
    SCOPED_TRACE(g.name);
    EXPECT_EQ(hycol::tables_crc32(host_tables(*g.f32)), g.info->crc32_f32);
    EXPECT_EQ(hycol::tables_crc32(host_tables(*g.q)), g.info->crc32_q);
  }
}

TEST(GeneratedC, FirmwareChecksTheFloatTables) {
  for (const Generated& g : kModels) {
    SCOPED_TRACE(g.name);
    EXPECT_EQ(hycol_model_f32_check(g.f32), HYCOL_OK);
    EXPECT_EQ(hycol_model_f32_crc32(g.f32), g.info->crc32_f32);

    // One parameter of one network changed by one ulp: a checksum error.
    ASSERT_GT(g.f32->network_count, 0);
    const hycol_mlp_f32& net = g.f32->networks[0];
    std::vector<float> parameters(net.parameters, net.parameters + hycol_mlp_parameter_count(&net));
    parameters[parameters.size() / 2] = std::nextafter(parameters[parameters.size() / 2], 1e9f);
    std::vector<hycol_mlp_f32> networks(g.f32->networks, g.f32->networks + g.f32->network_count);
    networks[0].parameters = parameters.data();
    hycol_model_f32 flipped = *g.f32;
    flipped.networks = networks.data();
    EXPECT_EQ(hycol_model_f32_check(&flipped), HYCOL_ERROR_CHECKSUM);
    networks[0].parameters = net.parameters;
    EXPECT_EQ(hycol_model_f32_check(&flipped), HYCOL_OK);  // the copy itself is fine
  }
}

TEST(GeneratedC, FirmwareChecksTheFixedPointTables) {
  for (const Generated& g : kModels) {
    SCOPED_TRACE(g.name);
    EXPECT_EQ(hycol_model_q_check(g.q), HYCOL_OK);
    EXPECT_EQ(hycol_model_q_crc32(g.q), g.info->crc32_q);
    ASSERT_GT(g.q->network_count, 0);
    const hycol_mlp_q& net = g.q->networks[0];
    std::size_t count = 0;
    for (unsigned l = 0; l + 1 < net.layer_count; ++l) count += std::size_t(net.sizes[l]) * net.sizes[l + 1] + net.sizes[l + 1];
    std::vector<std::int32_t> parameters(net.parameters, net.parameters + count);
    parameters[count / 2] ^= 1;
    std::vector<hycol_mlp_q> networks(g.q->networks, g.q->networks + g.q->network_count);
    networks[0].parameters = parameters.data();
    hycol_model_q flipped = *g.q;
    flipped.networks = networks.data();
    EXPECT_EQ(hycol_model_q_check(&flipped), HYCOL_ERROR_CHECKSUM);
  }
}

}  // namespace

namespace {

// The float tables' written-out layers (forward_layers, backward_layers)
// against the library's generic loops on the same network: equal bits, value
// and gradient, over the joints' whole turn and beyond.
TEST(GeneratedC, WrittenOutLayersGiveTheGenericLoopsBits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-7.0f, 7.0f);
  for (const auto& g : kModels) {
    SCOPED_TRACE(g.name);
    ASSERT_GT(g.f32->network_count, 0u);
    for (unsigned i = 0; i < g.f32->network_count; ++i) {
      const hycol_mlp_f32& written = g.f32->networks[i];
      ASSERT_NE(written.forward_layers, nullptr) << "network " << i;
      ASSERT_NE(written.backward_layers, nullptr) << "network " << i;
      hycol_mlp_f32 generic = written;
      generic.forward_layers = nullptr;
      generic.backward_layers = nullptr;
      const unsigned joints = written.sizes[0] / 2u;
      for (int sample = 0; sample < 20000; ++sample) {
        float q[HYCOL_MLP_MAX_JOINTS] = {};
        for (unsigned k = 0; k < joints; ++k) q[k] = angle(rng);
        float d_written = 0, d_generic = 0, g_written[HYCOL_MLP_MAX_JOINTS] = {}, g_generic[HYCOL_MLP_MAX_JOINTS] = {};
        ASSERT_EQ(hycol_mlp_f32_evaluate(&written, q, &d_written, g_written), HYCOL_MLP_OK);
        ASSERT_EQ(hycol_mlp_f32_evaluate(&generic, q, &d_generic, g_generic), HYCOL_MLP_OK);
        ASSERT_EQ(std::memcmp(&d_written, &d_generic, sizeof d_written), 0) << "network " << i << " sample " << sample;
        ASSERT_EQ(std::memcmp(g_written, g_generic, sizeof g_written), 0) << "network " << i << " sample " << sample;
      }
    }
  }
}

// The written-out forward kinematics against the generic loop (the same
// tables without it): equal frames (== : a product with a structural zero is
// left out, so a zero's sign may differ), distances and torques. Equal on
// this host, which does not fuse multiply-adds; where they are fused
// (Cortex-M4F) a left-out term can move a fusion, and the golden vectors
// compare that target with the host within their float tolerance.
TEST(GeneratedC, WrittenOutKinematicsGiveTheGenericLoopsValues) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> angle(-3.5f, 3.5f), rate(-10.0f, 10.0f);
  for (const auto& g : kModels) {
    SCOPED_TRACE(g.name);
    ASSERT_NE(g.f32->forward_kinematics, nullptr);
    hycol_model_f32 generic = *g.f32;
    generic.forward_kinematics = nullptr;
    static hycol_data_f32 written_data, generic_data;
    std::memset(&written_data, 0, sizeof written_data);
    std::memset(&generic_data, 0, sizeof generic_data);
    for (int sample = 0; sample < 20000; ++sample) {
      float q[HYCOL_MAX_JOINTS] = {}, v[HYCOL_MAX_JOINTS] = {};
      for (unsigned j = 0; j < g.joints; ++j) {
        q[j] = angle(rng);
        v[j] = rate(rng);
      }
      ASSERT_EQ(hycol_evaluate_f32(g.f32, &written_data, q, v), HYCOL_OK);
      ASSERT_EQ(hycol_evaluate_f32(&generic, &generic_data, q, v), HYCOL_OK);
      for (unsigned i = 0; i < g.f32->frame_count; ++i) {
        for (int k = 0; k < 9; ++k) ASSERT_EQ(written_data.frame_r[i][k], generic_data.frame_r[i][k]) << "frame " << i;
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(written_data.frame_p[i][k], generic_data.frame_p[i][k]) << "frame " << i;
          ASSERT_EQ(written_data.frame_axis[i][k], generic_data.frame_axis[i][k]) << "frame " << i;
          ASSERT_EQ(written_data.frame_moment[i][k], generic_data.frame_moment[i][k]) << "frame " << i;
        }
      }
      for (unsigned i = 0; i < g.pairs; ++i) ASSERT_EQ(written_data.distance[i], generic_data.distance[i]) << "pair " << i;
      for (unsigned j = 0; j < g.joints; ++j) ASSERT_EQ(written_data.tau[j], generic_data.tau[j]) << "joint " << j;
    }
  }
}

}  // namespace
