// The firmware model (firmware/src/model_f32.c) on the generated tables
// (generated/<name>/) against the host reference in double
// (hycol::SafetyReference: hycol::Model FK, capsule_distance, hycol::Mlp),
// and its Jacobians against finite differences of the reference distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <random>

#include "fw_models.hpp"
#include "hycol/crc32.h"
#include "hycol/safety_reference.hpp"
#include "test_support.hpp"

namespace {

using hycol::SafetyEvaluation;
using hycol::SafetyReference;

struct Loaded {
  hycol::Robot robot;
  hycol::SafetyModelDescription description;
  const hycol::fw::GeneratedModel* tables;
};

std::unique_ptr<Loaded> load(const std::string& config, const std::string& name) {
  auto out = std::make_unique<Loaded>();
  out->robot = hycol::load_robot(config);
  out->description = hycol::describe_safety_model(out->robot);
  out->tables = hycol::fw::find_generated_model(name);
  return out;
}

struct Worst {
  double capsule = 0, joint_space = 0, torque_relative = 0, jacobian = 0;
  double culled_excess = -1e30;  // max (d_fw - d_ref) over the culled pairs: <= 0 up to rounding
  double culled_margin = 1e30;   // min (d_fw - d0) over the culled pairs: > 0
  long active = 0, saturated = 0, excluded = 0, culled = 0, exact = 0;
};

// The torque tolerance: 1e-4 relative to the size of what tau_j sums,
// sum_i |f_i| max_k |J_ik| over the active pairs (the scale a float sum's
// rounding error is relative to; tau_ref itself can be a near-cancellation),
// plus 1e-5 |f_i| for a joint-space pair (below),
// plus what the distance tolerance (1e-5 m or rad) becomes through the
// stiffness, 1e-5 sum_i ke_i |J_ij|: near d0 the force -ke (d - d0) is small
// and its relative error large. torque_error() <= 1 is within tolerance.
std::vector<double> torque_tolerance(const SafetyEvaluation& ref, const hycol_model_f32& m, const Eigen::VectorXd& v) {
  std::vector<double> allowed(static_cast<std::size_t>(m.joint_count), 1e-9);
  for (const int i : ref.active) {
    const bool capsule = i < m.capsule_pair_count;
    const hycol_gains_f32& g = capsule ? m.capsule_gains : m.joint_space_gains;
    const double rate = v.size() ? ref.jacobian.row(i).dot(v) : 0.0;
    const double f = -double(g.ke) * (ref.distance[static_cast<std::size_t>(i)] - double(g.d0)) - double(g.kv) * rate;
    const double row_size = ref.jacobian.row(i).cwiseAbs().maxCoeff();
    // A network's gradient is a sum that cancels where d̂ flattens (deep in
    // collision) while its weights do not: its float error is absolute, not
    // relative to the gradient. Measured on Solo-12's 100,000 configurations:
    // 3e-6 where |∇d̂| = 0.028 (d = -1.61 rad, the 160,000-point shoulder);
    // allowed 1e-5, 3x that.
    const double gradient_floor = capsule ? 0.0 : 1e-5;
    for (int j = 0; j < m.joint_count; ++j)
      allowed[static_cast<std::size_t>(j)] += std::fabs(f) * (1e-4 * row_size + gradient_floor) +
                                              1e-5 * double(g.ke) * std::fabs(ref.jacobian(i, j));
  }
  return allowed;
}

double torque_error(double fw, double ref, double allowed) { return std::fabs(fw - ref) / allowed; }

Worst compare(Loaded& l, int count, std::uint64_t seed) {
  const hycol_model_f32& m = *l.tables->float_tables;
  SafetyReference reference(l.robot.model, l.description);
  const int n = m.joint_count;
  const int pairs = m.capsule_pair_count + m.joint_space_pair_count;
  EXPECT_EQ(reference.pair_count(), pairs);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-10.0, 10.0);
  auto data = std::make_unique<hycol_data_f32>();
  hycol_data_f32_init(data.get());
  Worst w;
  Eigen::VectorXd q(n), v(n);
  std::vector<float> qf(static_cast<std::size_t>(n)), vf(static_cast<std::size_t>(n)), row(static_cast<std::size_t>(n));
  for (int s = 0; s < count; ++s) {
    for (int j = 0; j < n; ++j) {
      qf[static_cast<std::size_t>(j)] = float(angle(rng));
      vf[static_cast<std::size_t>(j)] = float(speed(rng));
      q[j] = qf[static_cast<std::size_t>(j)];  // the same inputs for both
      v[j] = vf[static_cast<std::size_t>(j)];
    }
    const int32_t rc = hycol_evaluate_f32(&m, data.get(), qf.data(), vf.data());
    if (rc != HYCOL_OK) {
      ADD_FAILURE() << "hycol_evaluate_f32 returned " << rc;
      return w;
    }
    const SafetyEvaluation ref = reference.evaluate(q, v);
    for (int i = 0; i < pairs; ++i) {
      const double fw = data->distance[i], exact = ref.distance[static_cast<std::size_t>(i)];
      if (i < m.capsule_pair_count && data->culled[i]) {
        // The broad phase's bound stands in for the distance: below it, above d0.
        ++w.culled;
        w.culled_excess = std::max(w.culled_excess, fw - exact);
        w.culled_margin = std::min(w.culled_margin, fw - double(m.capsule_gains.d0));
        continue;
      }
      if (i < m.capsule_pair_count) ++w.exact;
      const double e = std::fabs(fw - exact);
      double& worst = i < m.capsule_pair_count ? w.capsule : w.joint_space;
      worst = std::max(worst, e);
    }
    // The comparable set: where d and its Jacobian are smooth. Excluded (and
    // counted): capsule segments closer than 1 mm (the normal is then rounding
    // noise: the segments intersect), and pairs within 1e-5 of their threshold
    // d0 (float and double may disagree on the activation, and the damping
    // term -kv d' switches on with it).
    bool comparable = true;
    for (int i = 0; i < pairs; ++i) {
      const double d = ref.distance[static_cast<std::size_t>(i)];
      const bool capsule = i < m.capsule_pair_count;
      const double d0 = capsule ? m.capsule_gains.d0 : m.joint_space_gains.d0;
      bool smooth = true;
      if (capsule) {
        const hycol_capsule_pair& cp = m.capsule_pairs[i];
        smooth = d + m.capsules[cp.capsule_a].radius + m.capsules[cp.capsule_b].radius > 1e-3;
      }
      if (std::fabs(d - d0) < 1e-5 || (!smooth && d < d0)) comparable = false;
      const bool active = std::find(ref.active.begin(), ref.active.end(), i) != ref.active.end();
      if (!smooth || (!active && (s % 16) != 0)) continue;
      EXPECT_EQ(hycol_pair_jacobian_f32(&m, data.get(), static_cast<uint32_t>(i), row.data()), HYCOL_OK);
      for (int j = 0; j < n; ++j)
        w.jacobian = std::max(w.jacobian, std::fabs(double(row[static_cast<std::size_t>(j)]) - ref.jacobian(i, j)));
    }
    if (!comparable) {
      ++w.excluded;
      continue;
    }
    const std::vector<double> scale = torque_tolerance(ref, m, v);
    for (int j = 0; j < n; ++j) {
      const double te = torque_error(data->tau[j], ref.tau[j], scale[static_cast<std::size_t>(j)]);
      w.torque_relative = std::max(w.torque_relative, te);
    }
    w.active += data->active_count;
    w.saturated += data->saturated != 0u;
    EXPECT_EQ(int(data->active_count), int(ref.active.size())) << "sample " << s;
  }
  return w;
}

void report(const char* robot, const Worst& w, int count) {
  std::printf("%s, %d configurations: max |d_fw - d_ref| capsule %.3g m, joint-space %.3g rad; "
              "torque error %.3g of the tolerance; Jacobian %.3g; %.2f active pairs per configuration, %ld saturated; "
              "%ld configurations on the non-smooth set left out of the torque comparison; "
              "broad phase: %ld capsule pairs culled, %ld exact, bound - exact <= %.3g m, bound - d0 >= %.3g m\n",
              robot, count, w.capsule, w.joint_space, w.torque_relative, w.jacobian, double(w.active) / count,
              w.saturated, w.excluded, w.culled, w.exact, w.culled_excess, w.culled_margin);
  ::testing::Test::RecordProperty("capsule_distance_error", hycol::test::sci(w.capsule));
  ::testing::Test::RecordProperty("joint_space_distance_error", hycol::test::sci(w.joint_space));
  ::testing::Test::RecordProperty("torque_relative_error", hycol::test::sci(w.torque_relative));
}

void check_equivalence(const std::string& config, const std::string& name) {
  auto l = load(config, name);
  ASSERT_NE(l->tables, nullptr) << "generated/" << name << " is not linked in";
  ASSERT_EQ(hycol_model_f32_check(l->tables->float_tables), HYCOL_OK);
  const std::vector<std::string> names = l->description.pair_names();
  const hycol_model_f32& m = *l->tables->float_tables;
  ASSERT_EQ(names.size(), std::size_t(m.capsule_pair_count + m.joint_space_pair_count));
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], m.pair_names[i]);
  constexpr int kCount = 100'000;
  const Worst w = compare(*l, kCount, 5);
  report(name.c_str(), w, kCount);
  EXPECT_LE(w.capsule, 1e-5);
  EXPECT_LE(w.joint_space, 1e-5);
  EXPECT_LE(w.torque_relative, 1.0);  // within torque_tolerance()
  EXPECT_LE(w.jacobian, 1e-4);
  EXPECT_GT(w.active, 0) << "no pair was ever active: the torque path was not exercised";
  EXPECT_LT(w.excluded, kCount / 20) << "the comparison left out too much";
  // The broad phase: a lower bound (to float rounding, 1e-5 as the distances),
  // never at or below d0, and exercised both ways.
  EXPECT_GT(w.culled, 0) << "the broad phase never culled a pair";
  EXPECT_GT(w.exact, 0);
  EXPECT_LE(w.culled_excess, 1e-5);
  EXPECT_GT(w.culled_margin, 0.0);
}

TEST(FwModelFloat, HookquadMatchesTheHostReference) {
  check_equivalence(hycol::test::bundled_config(), "hookquad");
}

TEST(FwModelFloat, Solo12MatchesTheHostReference) {
  HYCOL_REQUIRE_SHARED();
  check_equivalence(hycol::test::solo12_config(), "solo12");
}

// Every pair active (thresholds beyond any distance): the Jacobian and torque
// path of every pair, the saturation, and the firmware Jacobian against
// central differences of the reference distance.
TEST(FwModelFloat, EveryPairActiveSaturatesAndJacobiansMatchFiniteDifferences) {
  auto l = load(hycol::test::bundled_config(), "hookquad");
  ASSERT_NE(l->tables, nullptr);
  hycol_model_f32 m = *l->tables->float_tables;  // a copy: the tables stay shared
  m.capsule_gains.d0 = 10.0f;
  m.joint_space_gains.d0 = 100.0f;
  l->description.capsule_gains.d0 = 10.0;
  l->description.joint_space_gains.d0 = 100.0;
  SafetyReference reference(l->robot.model, l->description);
  const int n = m.joint_count, pairs = m.capsule_pair_count + m.joint_space_pair_count;
  auto data = std::make_unique<hycol_data_f32>();
  hycol_data_f32_init(data.get());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double worst_fd = 0, worst_tau = 0;
  long saturated = 0;
  for (int s = 0; s < 2000; ++s) {
    Eigen::VectorXd q(n);
    std::vector<float> qf(static_cast<std::size_t>(n)), row(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) q[j] = qf[static_cast<std::size_t>(j)] = float(angle(rng));
    ASSERT_EQ(hycol_evaluate_f32(&m, data.get(), qf.data(), nullptr), HYCOL_OK);
    ASSERT_EQ(int(data->active_count), pairs);
    const SafetyEvaluation ref = reference.evaluate(q);
    // Segments closer than 1 mm: the normal, hence J, is rounding noise there.
    std::vector<bool> smooth(static_cast<std::size_t>(pairs), true);
    bool all_smooth = true;
    for (int i = 0; i < m.capsule_pair_count; ++i) {
      const hycol_capsule_pair& cp = m.capsule_pairs[i];
      smooth[static_cast<std::size_t>(i)] = ref.distance[static_cast<std::size_t>(i)] +
                                                m.capsules[cp.capsule_a].radius + m.capsules[cp.capsule_b].radius >
                                            1e-3;
      all_smooth = all_smooth && smooth[static_cast<std::size_t>(i)];
    }
    const std::vector<double> scale = torque_tolerance(ref, m, Eigen::VectorXd());
    for (int j = 0; j < n; ++j) {
      ASSERT_TRUE(std::isfinite(data->tau[j]));
      ASSERT_LE(std::fabs(data->tau[j]), m.torque_limit[j]);
      if (all_smooth) worst_tau = std::max(worst_tau, torque_error(data->tau[j], ref.tau[j], scale[static_cast<std::size_t>(j)]));
    }
    saturated += data->saturated != 0u;
    const double h = 1e-6;
    for (int i = 0; i < pairs; ++i) {
      if (!smooth[static_cast<std::size_t>(i)]) continue;
      ASSERT_EQ(hycol_pair_jacobian_f32(&m, data.get(), static_cast<uint32_t>(i), row.data()), HYCOL_OK);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const double fd = (reference.evaluate(qp).distance[static_cast<std::size_t>(i)] -
                           reference.evaluate(qm).distance[static_cast<std::size_t>(i)]) / (2 * h);
        worst_fd = std::max(worst_fd, std::fabs(double(row[static_cast<std::size_t>(j)]) - fd));
      }
    }
    if (s == 200) break;  // finite differences: 200 configurations x pairs x joints
  }
  std::printf("every pair active: Jacobian vs central differences %.3g, torque error %.3g of the tolerance, %ld saturated\n",
              worst_fd, worst_tau, saturated);
  EXPECT_LE(worst_fd, 1e-4);
  EXPECT_LE(worst_tau, 1.0);  // within torque_tolerance()
  EXPECT_GT(saturated, 0) << "no torque reached its limit: saturation not exercised";
}

// Whatever arrives: non-finite or out-of-range inputs give a named code, zero
// torque, no active pair, and a counted fault; never a NaN.
TEST(FwModelFloat, BadInputsAreRejectedCountedAndSafe) {
  const hycol::fw::GeneratedModel* g = hycol::fw::find_generated_model("hookquad");
  ASSERT_NE(g, nullptr);
  const hycol_model_f32& m = *g->float_tables;
  auto data = std::make_unique<hycol_data_f32>();
  hycol_data_f32_init(data.get());
  std::vector<float> q(m.joint_count, 0.1f), v(m.joint_count, 0.0f);
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(), 101.0f, -1e30f};
  std::uint32_t expected_faults = 0;
  for (const float x : bad) {
    for (int which = 0; which < 2; ++which) {
      std::vector<float> qq = q, vv = v;
      if (which == 0) qq[3] = x;
      else vv[5] = x * 20.0f;
      ASSERT_EQ(hycol_evaluate_f32(&m, data.get(), qq.data(), vv.data()), HYCOL_ERROR_INPUT) << x;
      ++expected_faults;
      EXPECT_EQ(data->active_count, 0u);
      for (int j = 0; j < HYCOL_MAX_JOINTS; ++j) EXPECT_EQ(data->tau[j], 0.0f);
    }
  }
  EXPECT_EQ(data->faults[-HYCOL_ERROR_INPUT], expected_faults);
  EXPECT_EQ(hycol_evaluate_f32(nullptr, data.get(), q.data(), v.data()), HYCOL_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_evaluate_f32(&m, data.get(), nullptr, v.data()), HYCOL_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_evaluate_f32(&m, nullptr, q.data(), v.data()), HYCOL_ERROR_ARGUMENT);
  EXPECT_EQ(data->faults[-HYCOL_ERROR_ARGUMENT], 2u);
  float row[HYCOL_MAX_JOINTS];
  EXPECT_EQ(hycol_pair_jacobian_f32(&m, data.get(), 200u, row), HYCOL_ERROR_ARGUMENT);
  // A good input afterwards works again.
  EXPECT_EQ(hycol_evaluate_f32(&m, data.get(), q.data(), v.data()), HYCOL_OK);
}

// Each joint's clearance is the smallest d / d0 of the active pairs whose
// Jacobian row involves it (|J_j| > HYCOL_CLEARANCE_MIN_JACOBIAN) (recomputed here from the distances, the active
// list and hycol_pair_jacobian_f32), 1 when none does; 0 after an error.
// Its direction (away) is the sign of that pair's row entry.
TEST(FwModelFloat, ClearanceIsTheClosestActivePairOfEachJoint) {
  const hycol::fw::GeneratedModel* g = hycol::fw::find_generated_model("hookquad");
  ASSERT_NE(g, nullptr);
  const hycol_model_f32& m = *g->float_tables;
  auto data = std::make_unique<hycol_data_f32>();
  hycol_data_f32_init(data.get());
  for (int j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    EXPECT_EQ(data->clearance[j], 1.0f) << "before any evaluation";
    EXPECT_EQ(data->away[j], 0.0f);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> angle(-3.1f, 3.1f);
  std::vector<float> q(m.joint_count), v(m.joint_count, 0.0f), row(HYCOL_MAX_JOINTS);
  int partly = 0, untouched = 0;
  for (int s = 0; s < 2000; ++s) {
    for (float& x : q) x = angle(rng);
    ASSERT_EQ(hycol_evaluate_f32(&m, data.get(), q.data(), v.data()), HYCOL_OK);
    std::vector<float> expected(m.joint_count, 1.0f), away(m.joint_count, 0.0f);
    for (int a = 0; a < data->active_count; ++a) {
      const uint32_t pair = data->active[a];
      const float d0 = pair < m.capsule_pair_count ? m.capsule_gains.d0 : m.joint_space_gains.d0;
      const float share = d0 > 0 ? std::clamp(data->distance[pair] / d0, 0.0f, 1.0f) : 0.0f;
      ASSERT_EQ(hycol_pair_jacobian_f32(&m, data.get(), pair, row.data()), HYCOL_OK);
      for (std::size_t j = 0; j < m.joint_count; ++j)
        if (std::abs(row[j]) > HYCOL_CLEARANCE_MIN_JACOBIAN && share < expected[j]) {
          expected[j] = share;
          away[j] = row[j] > 0.0f ? 1.0f : -1.0f;
        }
    }
    for (int j = 0; j < m.joint_count; ++j) {
      EXPECT_FLOAT_EQ(data->clearance[j], expected[static_cast<std::size_t>(j)]) << "sample " << s << " joint " << j;
      EXPECT_EQ(data->away[j], away[static_cast<std::size_t>(j)]) << "sample " << s << " joint " << j;
      const float c = data->clearance[j];
      partly += c > 0.0f && c < 1.0f;
      untouched += c == 1.0f;
    }
  }
  EXPECT_GT(partly, 100) << "few joints between contact and activation: the test exercises little";
  EXPECT_GT(untouched, 100);
  q[3] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_EQ(hycol_evaluate_f32(&m, data.get(), q.data(), v.data()), HYCOL_ERROR_INPUT);
  for (int j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    EXPECT_EQ(data->clearance[j], 0.0f) << "after an error";
    EXPECT_EQ(data->away[j], 0.0f);
  }
}

// Damaged tables: a flipped parameter fails the CRC, a bad index the structure check.
TEST(FwModelFloat, DamagedTablesFailTheirCheck) {
  const hycol::fw::GeneratedModel* g = hycol::fw::find_generated_model("hookquad");
  ASSERT_NE(g, nullptr);
  const hycol_model_f32& good = *g->float_tables;
  ASSERT_EQ(hycol_model_f32_check(&good), HYCOL_OK);
  EXPECT_EQ(hycol_model_f32_crc32(&good), good.info->crc32_f32);

  std::vector<hycol_capsule_f32> capsules(good.capsules, good.capsules + good.capsule_count);
  capsules[0].radius = std::nextafter(capsules[0].radius, 1.0f);
  hycol_model_f32 m = good;
  m.capsules = capsules.data();
  EXPECT_EQ(hycol_model_f32_check(&m), HYCOL_ERROR_CHECKSUM);

  std::vector<hycol_capsule_pair> pairs(good.capsule_pairs, good.capsule_pairs + good.capsule_pair_count);
  pairs[0].capsule_b = good.capsule_count;
  m = good;
  m.capsule_pairs = pairs.data();
  EXPECT_EQ(hycol_model_f32_check(&m), HYCOL_ERROR_MODEL);

  std::vector<hycol_frame_f32> frames(good.frames, good.frames + good.frame_count);
  frames[0].parent = 0;  // its own parent: a cycle
  m = good;
  m.frames = frames.data();
  EXPECT_EQ(hycol_model_f32_check(&m), HYCOL_ERROR_MODEL);

  m = good;
  m.capsule_pair_count = HYCOL_MAX_CAPSULE_PAIRS + 1;
  EXPECT_EQ(hycol_model_f32_check(&m), HYCOL_ERROR_MODEL);
}

// Tables that were never checked: the first evaluation with them validates
// every index, so a bad one is HYCOL_ERROR_MODEL (counted, zero torque),
// never an out-of-bounds access (ASan build).
TEST(FwModelFloat, EvaluationRefusesBadIndicesWithoutTheCheck) {
  const hycol::fw::GeneratedModel* g = hycol::fw::find_generated_model("hookquad");
  ASSERT_NE(g, nullptr);
  const hycol_model_f32& good = *g->float_tables;
  auto data = std::make_unique<hycol_data_f32>();
  hycol_data_f32_init(data.get());
  std::vector<float> q(good.joint_count, 0.2f), v(good.joint_count, 0.1f);
  float row[HYCOL_MAX_JOINTS];
  std::vector<hycol_frame_f32> frames(good.frames, good.frames + good.frame_count);
  std::vector<hycol_capsule_f32> capsules(good.capsules, good.capsules + good.capsule_count);
  std::vector<hycol_capsule_pair> pairs(good.capsule_pairs, good.capsule_pairs + good.capsule_pair_count);
  std::vector<hycol_joint_space_pair_f32> js(good.joint_space_pairs, good.joint_space_pairs + good.joint_space_pair_count);
  const std::vector<std::function<void(hycol_model_f32&)>> damage = {
      [&](hycol_model_f32& m) { frames[3].joint = 200; m.frames = frames.data(); },
      [&](hycol_model_f32& m) { frames[5].parent = 9; m.frames = frames.data(); },
      [&](hycol_model_f32& m) { capsules[2].frame = 77; m.capsules = capsules.data(); },
      [&](hycol_model_f32& m) { pairs[4].capsule_a = 250; m.capsule_pairs = pairs.data(); },
      [&](hycol_model_f32& m) { js[1].joints[0] = 40; m.joint_space_pairs = js.data(); },
      [&](hycol_model_f32& m) { js[0].joint_count = 200; m.joint_space_pairs = js.data(); },
      [&](hycol_model_f32& m) { js[2].network = 9; m.joint_space_pairs = js.data(); },
      [&](hycol_model_f32& m) { m.capsule_pair_count = 200; },
      [&](hycol_model_f32& m) { m.joint_count = 0; },
  };
  // Validated once, then remembered: the damaged copies below are other tables.
  ASSERT_EQ(hycol_evaluate_f32(&good, data.get(), q.data(), v.data()), HYCOL_OK);
  EXPECT_EQ(data->validated, &good);
  std::uint32_t faults = 0;
  for (std::size_t k = 0; k < damage.size(); ++k) {
    frames.assign(good.frames, good.frames + good.frame_count);
    capsules.assign(good.capsules, good.capsules + good.capsule_count);
    pairs.assign(good.capsule_pairs, good.capsule_pairs + good.capsule_pair_count);
    js.assign(good.joint_space_pairs, good.joint_space_pairs + good.joint_space_pair_count);
    hycol_model_f32 m = good;
    damage[k](m);
    EXPECT_EQ(hycol_evaluate_f32(&m, data.get(), q.data(), v.data()), HYCOL_ERROR_MODEL) << "damage " << k;
    ++faults;
    EXPECT_EQ(data->active_count, 0u);
    for (int j = 0; j < HYCOL_MAX_JOINTS; ++j) EXPECT_EQ(data->tau[j], 0.0f);
    EXPECT_EQ(hycol_pair_jacobian_f32(&m, data.get(), 0u, row), HYCOL_ERROR_MODEL) << "damage " << k;
  }
  EXPECT_EQ(data->faults[-HYCOL_ERROR_MODEL], faults);
  EXPECT_EQ(data->validated, &good) << "a refused table set must not become the validated one";
}

TEST(FwCrc32, MatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(hycol_crc32_update(0u, reinterpret_cast<const uint8_t*>(s), 9u), 0xCBF43926u);
  // Incremental in any split.
  const uint32_t first = hycol_crc32_update(0u, reinterpret_cast<const uint8_t*>(s), 4u);
  EXPECT_EQ(hycol_crc32_update(first, reinterpret_cast<const uint8_t*>(s) + 4, 5u), 0xCBF43926u);
}

}  // namespace
