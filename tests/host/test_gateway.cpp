// The gateway loop (firmware/loop) driven tick by tick on the host by a
// scripted board: simulated MIT and moteus drivers answer every command, a
// scripted controller streams commands, and the tests read every frame the
// gateway sends. The state machine, relay math, clamping, timeouts,
// extrapolation and fault handling are checked here; the end-to-end runs on
// SocketCAN are #8's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <random>
#include <vector>

#include "hycol/loop/gateway.h"
#include "hycol_gateway_hookquad.h"
#include "hycol_gateway_solo12.h"
#include "hycol_model_hookquad.h"

namespace {

constexpr uint8_t kHostBus = 2;
constexpr uint32_t kTick = 100;

struct ScriptedBoard {
  uint64_t now = 0;
  std::deque<hycol_can_frame> rx[HYCOL_GW_MAX_BUSES];
  std::vector<hycol_can_frame> tx[HYCOL_GW_MAX_BUSES];
  bool refuse_sends = false;
  bool fault_led = false;
  int kicks = 0;
  hycol_board board() {
    hycol_board b;
    b.context = this;
    b.send = [](void* c, uint8_t bus, const hycol_can_frame* f) -> int32_t {
      auto* s = static_cast<ScriptedBoard*>(c);
      if (s->refuse_sends) return HYCOL_BOARD_BUSY;
      s->tx[bus].push_back(*f);
      return 0;
    };
    b.receive = [](void* c, uint8_t bus, hycol_can_frame* f) -> int32_t {
      auto* s = static_cast<ScriptedBoard*>(c);
      if (s->rx[bus].empty()) return 0;
      *f = s->rx[bus].front();
      s->rx[bus].pop_front();
      return 1;
    };
    b.now_us = [](void* c) { return static_cast<ScriptedBoard*>(c)->now; };
    b.watchdog_kick = [](void* c) { ++static_cast<ScriptedBoard*>(c)->kicks; };
    b.fault_output = [](void* c, bool on) { static_cast<ScriptedBoard*>(c)->fault_led = on; };
    return b;
  }
};

uint32_t to_uint(float x, float lo, float hi, int bits) {
  x = std::min(std::max(x, lo), hi);
  return static_cast<uint32_t>((x - lo) * static_cast<float>((1 << bits) - 1) / (hi - lo));
}
float to_float(uint32_t n, float lo, float hi, int bits) {
  return static_cast<float>(n) * (hi - lo) / static_cast<float>((1 << bits) - 1) + lo;
}

// What a mini-cheetah motor answers (6 bytes: id, p16, v12, t12).
hycol_can_frame mit_reply(const hycol_mit_ranges& r, uint8_t id, float p, float v, float t) {
  const uint32_t pi = to_uint(p, r.p_min, r.p_max, 16), vi = to_uint(v, r.v_min, r.v_max, 12),
                 ti = to_uint(t, r.t_min, r.t_max, 12);
  hycol_can_frame f{};
  f.id = 0;
  f.len = 6;
  f.data[0] = id;
  f.data[1] = static_cast<uint8_t>(pi >> 8);
  f.data[2] = static_cast<uint8_t>(pi & 0xFF);
  f.data[3] = static_cast<uint8_t>(vi >> 4);
  f.data[4] = static_cast<uint8_t>(((vi & 0xF) << 4) | (ti >> 8));
  f.data[5] = static_cast<uint8_t>(ti & 0xFF);
  return f;
}

struct MitCommand {
  float p, v, kp, kd, t;
};
MitCommand decode_mit_command(const hycol_mit_ranges& r, const hycol_can_frame& f) {
  const uint8_t* d = f.data;
  const uint32_t p = (uint32_t(d[0]) << 8) | d[1], v = (uint32_t(d[2]) << 4) | (d[3] >> 4),
                 kp = (uint32_t(d[3] & 0xF) << 8) | d[4], kd = (uint32_t(d[5]) << 4) | (d[6] >> 4),
                 t = (uint32_t(d[6] & 0xF) << 8) | d[7];
  return {to_float(p, r.p_min, r.p_max, 16), to_float(v, r.v_min, r.v_max, 12), to_float(kp, 0, r.kp_max, 12),
          to_float(kd, 0, r.kd_max, 12), to_float(t, r.t_min, r.t_max, 12)};
}

bool is_special(const hycol_can_frame& f, uint8_t last) {
  if (f.len != 8) return false;
  for (int k = 0; k < 7; ++k)
    if (f.data[k] != 0xFF) return false;
  return f.data[7] == last;
}

hycol_gw_config mit_config() {
  hycol_gw_config c{};
  c.motor_count = 12;
  c.bus_count = 3;
  c.host_bus = kHostBus;
  c.moteus_source = 0;
  c.buses[0] = {"can0", 1000000u, 1000000u, 0u};
  c.buses[1] = {"can1", 1000000u, 1000000u, 0u};
  c.buses[kHostBus] = {"host", 1000000u, 5000000u, 1u};
  for (uint8_t m = 0; m < 12; ++m) {
    hycol_gw_motor& mo = c.motors[m];
    mo.joint = m;
    mo.bus = m < 6 ? 0 : 1;
    mo.id = static_cast<uint8_t>(1 + m % 6);
    mo.protocol = HYCOL_GW_MIT;
    mo.mit = hycol_mit_ranges_mini_cheetah;
    mo.direction = (m % 2) ? -1.0f : 1.0f;
    mo.zero_offset = 0.0f;
    mo.gear_ratio = 1.0f;
    mo.torque_limit = 5.0f;
    mo.period_us = 1300;  // 12 motors every 13 ticks: 92 % of the ticks carry a command (95 % at most)
  }
  c.host_command_id = 0x100;
  c.host_state_id = 0x110;
  c.telemetry_id = 0x120;
  c.tick_us = kTick;
  c.host_timeout_us = 5000;
  c.reply_timeout_us = 3000;
  c.max_extrapolation_us = 1000;
  c.state_period_us = 1000;
  c.telemetry_period_us = 10000;
  c.kd_safe = 0.5f;
  c.damping_fraction = 0.3f;
  c.rearm_ticks = 10;
  return c;
}

// The world around the gateway: drivers at configured joint positions that
// answer every command, and a controller streaming its commands as fast as
// the gateway reads them (the next pair of frames once it has read the last).
struct World {
  hycol_gw_config config = mit_config();
  hycol_gateway gw{};
  ScriptedBoard board;
  hycol_board b = board.board();
  float q[12] = {};               // joint positions the drivers report
  bool mute[12] = {};             // drivers that stopped answering
  hycol_host_joint_command host[12] = {};
  bool host_streaming = true;
  unsigned host_frames = 3;  // bit k: the controller sends its frame k (joints 6k..6k+5)
  uint8_t host_flags = 0;
  std::vector<hycol_can_frame> last_sent[HYCOL_GW_MAX_BUSES];

  World() = default;
  World(const World&) = delete;  // the board's context points into this object
  World& operator=(const World&) = delete;
  // As `hycol generate` seals a configuration: the model's content hash and
  // the configuration's CRC-32, after every edit a test made.
  int32_t init(const hycol_model_f32* model = &hycol_hookquad_f32) {
    config.content_hash = model->info->content_hash;
    config.crc32 = hycol_gw_config_crc32(&config);
    return hycol_gw_init(&gw, &config, model);
  }

  const hycol_gw_motor* motor_for(uint8_t bus, uint8_t id) const {
    for (uint32_t m = 0; m < config.motor_count; ++m)
      if (config.motors[m].bus == bus && config.motors[m].id == id) return &config.motors[m];
    return nullptr;
  }

  void stream_host() {
    if (!board.rx[kHostBus].empty()) return;
    for (uint8_t first = 0; first < 12; first += 6) {
      if ((host_frames & (1u << (first / 6))) == 0) continue;
      hycol_host_command c{};
      c.first = first;
      c.count = 6;
      c.sequence = 7;
      c.flags = host_flags;
      for (int k = 0; k < 6; ++k) c.joint[k] = host[first + k];
      hycol_can_frame f;
      ASSERT_EQ(hycol_host_encode_command(&c, config.host_command_id, &f), HYCOL_CAN_OK);
      board.rx[kHostBus].push_back(f);
    }
  }

  // One tick; the drivers answer what was sent during it (they arrive next tick).
  void tick() {
    if (host_streaming) stream_host();
    for (auto& t : board.tx) t.clear();
    hycol_gw_tick(&gw, &b);
    for (uint8_t bus = 0; bus < 2; ++bus) {
      last_sent[bus] = board.tx[bus];
      for (const hycol_can_frame& f : board.tx[bus]) {
        const uint8_t id = static_cast<uint8_t>(f.id);
        const hycol_gw_motor* mo = motor_for(bus, id);
        ASSERT_NE(mo, nullptr) << "a frame to no motor: id " << f.id;
        if (mute[mo->joint]) continue;
        // The motor side: motor = direction · (joint - zero offset) · gear ratio.
        board.rx[bus].push_back(
            mit_reply(mo->mit, mo->id, mo->direction * (q[mo->joint] - mo->zero_offset) * mo->gear_ratio, 0.0f, 0.0f));
      }
    }
    board.now += kTick;
  }
  void run(int ticks) {
    for (int k = 0; k < ticks; ++k) tick();
  }

  // The MIT commands of the last tick, decoded, with their motors; the
  // enter-motor-mode frames left out. A frame to no motor, or a stop (exit
  // motor mode), is a test failure: every caller expects commands.
  struct Sent {
    const hycol_gw_motor* motor;
    MitCommand c;
  };
  std::vector<Sent> sent_commands() const {
    std::vector<Sent> out;
    for (uint8_t bus = 0; bus < 2; ++bus)
      for (const hycol_can_frame& f : last_sent[bus]) {
        const hycol_gw_motor* mo = motor_for(bus, static_cast<uint8_t>(f.id));
        if (mo == nullptr) {
          ADD_FAILURE() << "a frame to no motor: bus " << int(bus) << " id " << f.id;
          continue;
        }
        EXPECT_FALSE(is_special(f, HYCOL_MIT_EXIT_MOTOR_MODE)) << "joint " << mo->joint << ": stopped";
        if (is_special(f, HYCOL_MIT_ENTER_MOTOR_MODE) || is_special(f, HYCOL_MIT_EXIT_MOTOR_MODE)) continue;
        out.push_back({mo, decode_mit_command(mo->mit, f)});
      }
    return out;
  }
};

// A standing pose of the bundled robot: far from every collision.
void standing(World& w) {
  for (float& v : w.q) v = 0.0f;
}

TEST(Gateway, InitRefusesContradictoryConfigurations) {
  World w;
  EXPECT_EQ(w.init(), 0);
  auto refused = [](auto edit) {
    World v;
    edit(v.config);
    return v.init() == HYCOL_GW_ERR_CONFIG;
  };
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[3].joint = 2; }));        // a joint twice
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[1].id = c.motors[0].id; })); // an id twice on a bus
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].bus = kHostBus; }));   // a motor on the host bus
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].direction = 0.5f; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].gear_ratio = 0.0f; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].torque_limit = NAN; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].period_us = 50; }));   // faster than the tick
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].period_us = 20000000u; }));  // beyond 10 s
  // One command per tick at most 95 % of the ticks: 11 motors every 13
  // ticks and one every 2 ticks is 1.35.
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].period_us = 200; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.reply_timeout_us = 20000000u; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.max_extrapolation_us = c.reply_timeout_us + 1; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motor_count = 11; }));            // the model has 12 joints
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.damping_fraction = 1.5f; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.rearm_ticks = 0; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.buses[kHostBus].fd = 0; }));   // the host link needs FD
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.buses[0].name = nullptr; }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].mit.reply = static_cast<hycol_mit_reply_format>(7); }));
  EXPECT_TRUE(refused([](hycol_gw_config& c) { c.motors[0].protocol = HYCOL_GW_MOTEUS; c.motors[0].moteus_kp = 1.0f;
                                                c.motors[0].moteus_kd = 1.0f; }));  // moteus on a classic bus
  EXPECT_EQ(hycol_gw_init(nullptr, &w.config, &hycol_hookquad_f32), HYCOL_GW_ERR_ARGUMENT);
}

TEST(Gateway, BootsWaitsForEveryDriverAndArmsOnlyOnRequest) {
  World w;
  ASSERT_EQ(w.init(), 0);
  standing(w);
  w.tick();
  EXPECT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS);
  // Before any reply every motor gets its stop (which also polls it).
  EXPECT_TRUE(is_special(w.last_sent[0][0], HYCOL_MIT_EXIT_MOTOR_MODE));
  w.run(40);
  EXPECT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS) << "no ARM request: stays waiting";
  EXPECT_TRUE(w.board.fault_led);
  // The flag arrives with the controller's next frames, read one a tick
  // (after those already queued): within a few ticks.
  w.host_flags = HYCOL_HOST_ARM;
  w.run(5);
  EXPECT_EQ(w.gw.state, HYCOL_GW_ARMED);
  EXPECT_FALSE(w.board.fault_led);
  EXPECT_EQ(w.gw.latched, 0u);
  EXPECT_GT(w.board.kicks, 40);
}

TEST(Gateway, ArmingNeedsEveryDriverFreshForRearmTicks) {
  World w;
  ASSERT_EQ(w.init(), 0);
  w.mute[7] = true;
  w.host_flags = HYCOL_HOST_ARM;
  w.run(60);
  EXPECT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS) << "joint 7 never answered";
  w.mute[7] = false;
  // Joint 7's first reply (its motor is commanded once a period).
  const uint64_t before = w.gw.joint[7].time_us;
  for (int k = 0; k < 20 && w.gw.joint[7].time_us == before; ++k) w.tick();
  ASSERT_NE(w.gw.joint[7].time_us, before);
  ASSERT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS);
  // Fresh since then: not armed before rearm_ticks ticks' time, armed just after.
  const int rearm = static_cast<int>(w.config.rearm_ticks);
  w.run(rearm - 2);
  EXPECT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS) << "answering for fewer than rearm_ticks";
  w.run(4);
  EXPECT_EQ(w.gw.state, HYCOL_GW_ARMED);
}

void arm(World& w) {
  ASSERT_EQ(w.init(), 0);
  w.host_flags = HYCOL_HOST_ARM;
  w.run(40);
  w.host_flags = 0;
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
}

TEST(Gateway, ArmedRelaysTheHostCommandPlusTheSafetyTorqueClamped) {
  World w;
  arm(w);
  for (int j = 0; j < 12; ++j) w.host[j] = {0.1f * static_cast<float>(j % 3), 0.5f, 20.0f, 0.3f, 1.25f};
  w.host[4].tau = 30.0f;  // beyond the 5 N·m limit
  w.run(20);
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
  int seen = 0;
  for (const auto& [mo, c] : w.sent_commands()) {
    const int j = mo->joint;
    const float d = mo->direction;
    const float step_p = 25.0f / 65535.0f, step_v = 130.0f / 4095.0f, step_t = 36.0f / 4095.0f;
    EXPECT_NEAR(c.p, d * w.host[j].q, 1.01f * step_p) << j;
    EXPECT_NEAR(c.v, d * w.host[j].v, 1.01f * step_v) << j;
    EXPECT_NEAR(c.kp, 20.0f, 500.0f / 4095.0f) << j;
    EXPECT_NEAR(c.kd, 0.3f, 5.0f / 4095.0f) << j;
    const float expected = std::min(5.0f, std::max(-5.0f, w.host[j].tau + w.gw.tau_safety[j]));
    EXPECT_NEAR(c.t, d * expected, 1.01f * step_t) << j;
    EXPECT_LE(std::abs(c.t), 5.0f + step_t) << j;
    ++seen;
  }
  EXPECT_GT(seen, 0);
}

TEST(Gateway, APullIntoTheClosestPairHasItsStiffnessScaledByTheClearance) {
  // Part way to the crossed legs; the controller pulls every joint that an active
  // pair involves 0.5 rad into its closest pair (against data.away) or out
  // of it, with kp 600 N·m/rad, beyond the MIT drive's 500. Relayed: into,
  // the drive's 500 times the clearance (d / d0 of that pair); out of it and
  // on the joints no active pair involves, the drive's 500 (its encoder's
  // clamp).
  // A pose part way to the crossed legs, where some joint's closest pair is
  // active but still open (clearance between 0.2 and 0.9), so that the
  // drive's limit on kp matters.
  const float crossed[12] = {0, 1.2f, -1.0f, 0, 0, 0, 0, -1.3f, 1.9f, 0, 0, 0};
  float pose[12] = {};
  {
    hycol_data_f32 probe;
    hycol_data_f32_init(&probe);
    const float zero[12] = {};
    bool found = false;
    for (int step = 1; step <= 100 && !found; ++step) {
      for (int j = 0; j < 12; ++j) pose[j] = crossed[j] * static_cast<float>(step) / 100.0f;
      ASSERT_EQ(hycol_evaluate_f32(&hycol_hookquad_f32, &probe, pose, zero), HYCOL_OK);
      for (int j = 0; j < 12; ++j) found = found || (probe.clearance[j] > 0.2f && probe.clearance[j] < 0.9f);
    }
    ASSERT_TRUE(found) << "no pose between standing and crossed with a partly open pair";
  }
  World w;
  arm(w);
  for (int j = 0; j < 12; ++j) {
    w.q[j] = pose[j];
    w.host[j] = {pose[j], 0, 600.0f, 0.1f, 0};
  }
  w.run(30);
  ASSERT_TRUE(w.gw.model_evaluated);
  bool into[12] = {};
  for (int j = 0; j < 12; ++j) {
    const float away = w.gw.data.away[j];
    into[j] = (j % 2 == 0) && away != 0.0f;  // even joints into their pair, odd ones out of it
    w.host[j].q = pose[j] + (into[j] ? -0.5f : 0.5f) * away;
  }
  w.run(4);  // the new commands read (a frame a tick)
  const float step = 500.0f / 4095.0f;
  int scaled = 0, kept = 0, partly = 0;
  for (int k = 0; k < 30; ++k) {
    w.tick();
    ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
    for (const auto& [mo, c] : w.sent_commands()) {
      const int j = mo->joint;
      // Into its pair by the model's direction now (a joint on the pair's
      // plane of symmetry, such as an HAA here, has a J entry near 0
      // whose sign may turn between evaluations).
      const float away = w.gw.data.away[j];
      if ((w.host[j].q - w.gw.q_hat[j]) * away < 0.0f) {
        ASSERT_LT(w.gw.data.clearance[j], 1.0f);
        EXPECT_NEAR(c.kp, 500.0f * w.gw.data.clearance[j], step) << j;
        scaled += into[j];
        partly += into[j] && w.gw.data.clearance[j] > 0.05f;
      } else {
        EXPECT_NEAR(c.kp, 500.0f, step) << j;
        kept += !into[j];
      }
    }
  }
  EXPECT_GT(scaled, 0) << "no joint pulled into its pair";
  EXPECT_GT(partly, 0) << "no joint scaled by a clearance above 0: the drive's kp limit untested";
  EXPECT_GT(kept, 0);
  // Safety off (the comparison run): no safety torque, no scaling.
  hycol_gw_set_safety_torque(&w.gw, false);
  for (int k = 0; k < 30; ++k) {
    w.tick();
    for (const auto& [mo, c] : w.sent_commands()) {
      EXPECT_NEAR(c.kp, 500.0f, step) << mo->joint;
    }
  }
}

TEST(Gateway, SafetyTorquePushesCrossedLegsApart) {
  // The left legs crossed (the demo's pose): the model's torque must reach the frames.
  World w;
  arm(w);
  const float crossed[12] = {0, 1.2f, -1.0f, 0, 0, 0, 0, -1.3f, 1.9f, 0, 0, 0};
  for (int j = 0; j < 12; ++j) {
    w.q[j] = crossed[j];
    w.host[j] = {crossed[j], 0, 10.0f, 0.1f, 0};
  }
  w.run(30);  // every motor answers within a period (12 ticks)
  float largest = 0;
  for (int j = 0; j < 12; ++j) largest = std::max(largest, std::abs(w.gw.tau_safety[j]));
  EXPECT_GT(largest, 0.1f) << "no safety torque with the legs crossed";
  EXPECT_TRUE(w.gw.model_evaluated);
}

TEST(Gateway, HostTimeoutGoesSafeWithDampingAndSafetyTorque) {
  World w;
  arm(w);
  w.host_streaming = false;
  w.run(int(w.config.host_timeout_us / kTick) + 2);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_HOST_TIMEOUT, 0u);
  EXPECT_EQ(w.gw.fault_count[1], 1u);
  EXPECT_TRUE(w.board.fault_led);
  w.run(10);
  int damping = 0;
  for (const auto& [mo, c] : w.sent_commands()) {
    EXPECT_NEAR(c.kp, 0.0f, 1e-6f);
    EXPECT_NEAR(c.kd, 0.5f, 5.0f / 4095.0f);
    EXPECT_NEAR(c.t, mo->direction * w.gw.tau_safety[mo->joint], 36.0f / 4095.0f);
    ++damping;
  }
  EXPECT_GT(damping, 0);
}

TEST(Gateway, LostDriverIsDampedWithoutSafetyTorqueTheOthersWithIt) {
  // A drive whose replies are lost may still hear its commands: damping on
  // its own measurement (kp 0, kd_safe, no torque: the model's view of the
  // joint is stale) slows it, where a stop would let it coast (Solo-12's
  // loss run, e2e.loss.solo12, collided so).
  World w;
  arm(w);
  w.mute[3] = true;
  w.run(int(w.config.reply_timeout_us / kTick) + 3);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_REPLY_TIMEOUT, 0u);
  int lost = 0, others = 0;
  for (int k = 0; k < 40; ++k) {  // two periods: every motor commanded twice
    w.tick();
    for (const auto& [mo, c] : w.sent_commands()) {
      EXPECT_NEAR(c.kp, 0.0f, 1e-6f);
      EXPECT_NEAR(c.kd, w.config.kd_safe, 5.0f / 4095.0f);
      if (mo->joint == 3) {
        EXPECT_NEAR(c.t, 0.0f, 36.0f / 4095.0f) << "no safety torque on the stale joint";
        ++lost;
      } else {
        EXPECT_NEAR(c.t, mo->direction * w.gw.tau_safety[mo->joint], 36.0f / 4095.0f);
        ++others;
      }
    }
  }
  EXPECT_GE(lost, 1);
  EXPECT_GE(others, 11);
}

TEST(Gateway, RearmNeedsClearedFaultsAndAnArmRequest) {
  World w;
  arm(w);
  w.host_streaming = false;
  w.run(60);
  ASSERT_EQ(w.gw.state, HYCOL_GW_SAFE);
  w.host_streaming = true;
  w.host_flags = HYCOL_HOST_ARM;
  w.run(20);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE) << "a latched fault blocks re-arming";
  // The host bus carries a command frame every other tick or so (one host
  // frame a tick, read or sent): a few ticks for the flags to arrive.
  w.host_flags = HYCOL_HOST_CLEAR_FAULTS;
  w.run(5);
  EXPECT_EQ(w.gw.latched, 0u);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE) << "clearing is not arming";
  w.host_flags = HYCOL_HOST_ARM;
  w.run(5);
  EXPECT_EQ(w.gw.state, HYCOL_GW_ARMED);
}

// Asked to clear faults and arm for 50 ticks, the gateway stays SAFE with
// bad tables latched.
void expect_never_arms(World& w) {
  w.host_flags = HYCOL_HOST_ARM | HYCOL_HOST_CLEAR_FAULTS;
  w.run(50);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_TABLES, 0u);
}

TEST(Gateway, BadTablesNeverArm) {
  static hycol_model_f32 broken;
  broken = hycol_hookquad_f32;
  broken.capsule_gains.d0 += 0.001f;  // the CRC no longer matches
  World w;
  ASSERT_EQ(w.init(&broken), 0);
  expect_never_arms(w);
}

// A configuration changed after it was sealed (a flipped bit in flash), or
// sealed for other tables, is caught at BOOT: SAFE, never armed.
TEST(Gateway, AConfigurationOfOtherTablesOrWithAWrongCrcNeverArms) {
  {
    World w;
    ASSERT_EQ(w.init(), 0);
    EXPECT_EQ(hycol_gw_config_verify(&w.config, hycol_hookquad_f32.info), 0);
    w.config.motors[4].torque_limit = 50.0f;  // still a valid configuration: init would take it
    EXPECT_EQ(hycol_gw_config_check(&w.config, 12), 0);
    EXPECT_EQ(hycol_gw_config_verify(&w.config, hycol_hookquad_f32.info), HYCOL_GW_ERR_CRC);
    expect_never_arms(w);
  }
  {
    World w;
    ASSERT_EQ(w.init(), 0);
    w.config.content_hash = "0123456789abcdef";  // another generation's tables
    w.config.crc32 = hycol_gw_config_crc32(&w.config);
    EXPECT_EQ(hycol_gw_config_verify(&w.config, hycol_hookquad_f32.info), HYCOL_GW_ERR_HASH);
    expect_never_arms(w);
  }
}

// Every field is in the CRC: a change of any one changes it.
TEST(Gateway, ConfigurationCrcCoversEveryField) {
  World w;
  ASSERT_EQ(w.init(), 0);
  const uint32_t sealed = w.config.crc32;
  auto changes = [&](auto edit) {
    hycol_gw_config c = w.config;
    edit(c);
    return hycol_gw_config_crc32(&c) != sealed;
  };
  EXPECT_EQ(hycol_gw_config_crc32(&w.config), sealed);
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.moteus_source = 1; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.buses[1].name = "can9"; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.buses[0].bitrate = 500000u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.buses[2].data_bitrate = 2000000u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.motors[11].mit.t_max = 17.0f; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.motors[11].mit.reply = HYCOL_MIT_REPLY_8; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.motors[0].zero_offset = 0.001f; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.motors[5].period_us = 300u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.host_state_id = 0x111u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.max_extrapolation_us = 999u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.telemetry_period_us = 20000u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.damping_fraction = 0.31f; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.rearm_ticks = 11u; }));
  EXPECT_TRUE(changes([](hycol_gw_config& c) { c.content_hash = "x"; }));
  EXPECT_FALSE(changes([](hycol_gw_config& c) { c.motors[11].joint = c.motors[11].joint; }));
}

TEST(Gateway, MalformedHostFramesAreFaultsAndNothingNonFiniteOrBeyondLimitsIsSent) {
  World w;
  arm(w);
  std::mt19937 rng(3);
  const auto check_sent = [&] {
    for (uint8_t bus = 0; bus < 2; ++bus)
      for (const hycol_can_frame& s : w.last_sent[bus]) {
        if (is_special(s, 0xFC) || is_special(s, 0xFD)) continue;
        const hycol_gw_motor* mo = w.motor_for(bus, static_cast<uint8_t>(s.id));
        ASSERT_NE(mo, nullptr);
        const MitCommand c = decode_mit_command(mo->mit, s);
        ASSERT_TRUE(std::isfinite(c.t));
        ASSERT_LE(std::abs(c.t), mo->torque_limit + 36.0f / 4095.0f);
      }
  };
  for (int k = 0; k < 300; ++k) {
    hycol_can_frame f{};
    f.id = w.config.host_command_id;
    f.len = (k % 7 == 0) ? 32 : 64;
    f.flags = HYCOL_CAN_FD;
    for (auto& byte : f.data) byte = static_cast<uint8_t>(rng());
    f.data[0] = static_cast<uint8_t>(rng() % 8);
    f.data[3] = static_cast<uint8_t>(rng() % 8);
    w.board.rx[kHostBus].push_back(f);
    // Garbage from the motor buses too: unknown ids and broken replies.
    hycol_can_frame g{};
    g.id = rng() & 0x7FF;
    g.len = static_cast<uint8_t>(rng() % 9);
    for (auto& byte : g.data) byte = static_cast<uint8_t>(rng());
    w.board.rx[k % 2].push_back(g);
    w.host_flags = (k % 50 == 0) ? (HYCOL_HOST_CLEAR_FAULTS | HYCOL_HOST_ARM) : 0;
    w.tick();
    check_sent();
  }
  // The gateway reads one frame a tick from the motor buses and one from
  // the host bus: the garbage queued faster than that is read afterwards.
  w.host_flags = 0;
  for (int k = 0; k < 2000 && !(w.board.rx[0].empty() && w.board.rx[1].empty() && w.board.rx[kHostBus].empty()); ++k) {
    w.tick();
    check_sent();
  }
  EXPECT_GT(w.gw.fault_count[2], 0u) << "host-invalid counted";
  EXPECT_GT(w.gw.frames_received, 600u);
}

// ---- host link codec (firmware/loop/src/host_link.c) ----------------------

hycol_can_frame host_command_frame(uint8_t first, uint8_t count, float base) {
  hycol_host_command c{};
  c.first = first;
  c.count = count;
  c.sequence = 7;
  c.flags = HYCOL_HOST_ARM;
  for (int k = 0; k < count; ++k)
    c.joint[k] = {base + 0.1f * k, -2.0f * base + k, 10.0f + k, 0.1f * k, 0.5f - 0.05f * k};
  hycol_can_frame f{};
  EXPECT_EQ(hycol_host_encode_command(&c, 0x10, &f), HYCOL_CAN_OK);
  return f;
}

TEST(HostLink, DecodeCountsWritesOnlyItsJointsAndAgreesWithDecode) {
  const hycol_can_frame f = host_command_frame(6, 5, 1.25f);
  hycol_host_command c;
  ASSERT_EQ(hycol_host_decode_command(&f, 12, &c), HYCOL_CAN_OK);
  int16_t counts[12 * HYCOL_HOST_COUNTS_PER_JOINT];
  std::memset(counts, 0x5A, sizeof counts);
  hycol_host_command_header h;
  ASSERT_EQ(hycol_host_decode_command_counts(&f, 12, &h, counts), HYCOL_CAN_OK);
  hycol_host_joint_command joints[12];
  for (int j = 0; j < 12; ++j) joints[j] = hycol_host_joint_from_counts(&counts[5 * j]);
  int16_t untouched[HYCOL_HOST_COUNTS_PER_JOINT];
  std::memset(untouched, 0x5A, sizeof untouched);
  const hycol_host_joint_command before = hycol_host_joint_from_counts(untouched);
  EXPECT_EQ(h.first, 6);
  EXPECT_EQ(h.count, 5);
  EXPECT_EQ(h.sequence, 7);
  EXPECT_EQ(h.flags, HYCOL_HOST_ARM);
  for (int j = 0; j < 12; ++j) {
    if (j >= 6 && j < 11) {
      EXPECT_EQ(std::memcmp(&joints[j], &c.joint[j - 6], sizeof joints[j]), 0) << j;
      EXPECT_NEAR(joints[j].q, 1.25f + 0.1f * (j - 6), HYCOL_HOST_Q_LSB) << j;
      EXPECT_NEAR(joints[j].kp, 10.0f + (j - 6), HYCOL_HOST_KP_LSB) << j;
    } else {
      EXPECT_EQ(std::memcmp(&joints[j], &before, sizeof before), 0) << j;
    }
  }
  EXPECT_EQ(c.joint[5].q, 0.0f);  // past count: zero
}

TEST(HostLink, MalformedCommandsAreRefusedAndWriteNothing) {
  std::vector<std::pair<hycol_can_frame, int32_t>> cases;
  const hycol_can_frame good = host_command_frame(0, 6, 0.5f);
  for (int k = 0; k < 6; ++k) {
    for (int v = 0; v < 5; ++v) {
      hycol_can_frame f = good;
      f.data[4 + 10 * k + 2 * v] = 0x00;  // 0x8000, "no value"
      f.data[5 + 10 * k + 2 * v] = 0x80;
      cases.push_back({f, HYCOL_CAN_ERR_RANGE});
    }
    for (int gain = 2; gain <= 3; ++gain) {
      hycol_can_frame f = good;
      f.data[5 + 10 * k + 2 * gain] = 0xFF;  // a negative kp or kd
      cases.push_back({f, HYCOL_CAN_ERR_RANGE});
    }
  }
  hycol_can_frame f = good;
  f.data[3] = 0;
  cases.push_back({f, HYCOL_CAN_ERR_RANGE});
  f = good;
  f.data[3] = 7;
  cases.push_back({f, HYCOL_CAN_ERR_RANGE});
  f = good;
  f.data[0] = 7;  // 7 + 6 > 12
  cases.push_back({f, HYCOL_CAN_ERR_RANGE});
  f = good;
  f.len = 48;
  cases.push_back({f, HYCOL_CAN_ERR_LENGTH});
  f = good;
  f.flags = 0;
  cases.push_back({f, HYCOL_CAN_ERR_LENGTH});
  for (const auto& [frame, rc] : cases) {
    hycol_host_command c;
    std::memset(&c, 0x5A, sizeof c);
    const hycol_host_command c0 = c;
    EXPECT_EQ(hycol_host_decode_command(&frame, 12, &c), rc);
    EXPECT_EQ(std::memcmp(&c, &c0, sizeof c), 0);
    hycol_host_command_header h;
    std::memset(&h, 0x5A, sizeof h);
    const hycol_host_command_header h0 = h;
    int16_t counts[12 * HYCOL_HOST_COUNTS_PER_JOINT];
    std::memset(counts, 0x5A, sizeof counts);
    EXPECT_EQ(hycol_host_decode_command_counts(&frame, 12, &h, counts), rc);
    for (const int16_t n : counts) EXPECT_EQ(n, 0x5A5A);
    EXPECT_EQ(std::memcmp(&h, &h0, sizeof h), 0);
  }
  // A good frame: its counts as they are, at 5·first.
  int16_t counts[12 * HYCOL_HOST_COUNTS_PER_JOINT] = {};
  hycol_can_frame later = host_command_frame(6, 6, 0.25f);
  hycol_host_command_header h;
  ASSERT_EQ(hycol_host_decode_command_counts(&later, 12, &h, counts), HYCOL_CAN_OK);
  hycol_host_command decoded;
  ASSERT_EQ(hycol_host_decode_command(&later, 12, &decoded), HYCOL_CAN_OK);
  for (int k = 0; k < 6; ++k) {
    const hycol_host_joint_command j = hycol_host_joint_from_counts(&counts[5 * (6 + k)]);
    EXPECT_EQ(std::memcmp(&j, &decoded.joint[k], sizeof j), 0) << k;
  }
  for (int i = 0; i < 30; ++i) EXPECT_EQ(counts[i], 0) << i;  // joints 0..5 untouched
}

TEST(HostLink, StateFrameInPlaceIsTheEncodedOne) {
  hycol_host_state s{};
  s.first = 6;
  s.count = 5;
  s.state = HYCOL_GW_ARMED;
  s.sequence = 9;
  s.faults = 0x12345678u;
  const float nan = std::nanf("");
  const float q[5] = {0.1234f, -6.6f, nan, 6.5f, -0.00011f};
  for (int k = 0; k < 5; ++k) s.joint[k] = {q[k], 70.0f * (k - 2), -0.001f * k, 123456u * k};
  s.joint[4].age_us = 7000000u;
  hycol_can_frame a;
  std::memset(&a, 0xEE, sizeof a);
  hycol_host_encode_state(&s, 0x20, &a);
  hycol_can_frame b;
  std::memset(&b, 0x11, sizeof b);
  hycol_host_state_header(&b, 0x20, 6, 5, HYCOL_GW_ARMED, 9, 0x12345678u);
  for (int k = 0; k < 5; ++k) hycol_host_state_joint(&b, k, s.joint[k].q, s.joint[k].v, s.joint[k].tau, s.joint[k].age_us);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.len, 64);
  EXPECT_EQ(a.len, b.len);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(std::memcmp(a.data, b.data, 64), 0);
  for (int i = 48; i < 64; ++i) EXPECT_EQ(a.data[i], 0) << i;  // after the last joint: cleared
  EXPECT_EQ(a.reserved[0] | a.reserved[1], 0);
  EXPECT_EQ(b.reserved[0] | b.reserved[1], 0);
  hycol_host_state d;
  ASSERT_EQ(hycol_host_decode_state(&a, &d), HYCOL_CAN_OK);
  EXPECT_NEAR(d.joint[0].q, 0.1234f, HYCOL_HOST_Q_LSB / 2);
  EXPECT_NEAR(d.joint[1].q, -32767 * HYCOL_HOST_Q_LSB, 1e-6f);  // saturated, not the NaN count
  EXPECT_TRUE(std::isnan(d.joint[2].q));
  EXPECT_NEAR(d.joint[4].q, -0.0002f, 1e-7f);  // -0.55 counts: the nearest, -1
  EXPECT_NEAR(d.joint[0].v, -32767 * HYCOL_HOST_V_LSB, 1e-4f);  // -140 rad/s saturates
  EXPECT_NEAR(d.joint[3].v, 32767 * HYCOL_HOST_V_LSB, 1e-4f);  // +70 too
  EXPECT_EQ(d.joint[2].v, 0.0f);
  EXPECT_EQ(d.joint[1].age_us, 123450u);   // 10 µs units
  EXPECT_EQ(d.joint[4].age_us, 655350u);   // saturated
}

// The gateway takes host positions without a range check of its own: every
// int16 count of the host link is inside the model's input range.
TEST(Gateway, EveryHostPositionIsInsideTheModelsRange) {
  EXPECT_LT(32767.0f * HYCOL_HOST_Q_LSB, HYCOL_MAX_ABS_Q);
  EXPECT_LT(32767.0f * HYCOL_HOST_V_LSB, HYCOL_MAX_ABS_V);
}

// The tick works on the clock's low 32 bits (ages, due times): a run across
// their wrap (71.6 minutes after boot) keeps every rate, timeout and state.
TEST(Gateway, RunsAcrossTheWrapOfTheClocksLow32Bits) {
  World w;
  w.board.now = (uint64_t{1} << 32) - 2000000u;  // 2 s before the wrap
  arm(w);
  for (int j = 0; j < 12; ++j) w.host[j] = {0.05f, 0, 5.0f, 0.1f, 0};
  int ticks = 0, commands = 0;
  for (; w.board.now < (uint64_t{1} << 32) + 2000000u; ++ticks) {
    w.tick();
    commands += static_cast<int>(w.last_sent[0].size() + w.last_sent[1].size());
    ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED) << "at " << w.board.now << " µs, faults " << w.gw.latched;
  }
  EXPECT_EQ(w.gw.latched, 0u);
  EXPECT_EQ(w.gw.deadline_misses, 0u);
  // 12 motors every 13 ticks: 12 commands in every 13 ticks.
  EXPECT_NEAR(commands, ticks * 12 / 13, 12);
}

TEST(Gateway, ExtrapolatesTheStateByItsVelocity) {
  World w;
  arm(w);
  // A reply with velocity 2 rad/s on joint 0, then 500 µs without one.
  w.mute[0] = true;
  w.board.rx[0].clear();
  w.board.rx[0].push_back(mit_reply(w.config.motors[0].mit, w.config.motors[0].id, 0.3f, 2.0f, 0.0f));
  // The motor buses take turns to be read: the reply is read within two
  // ticks (the others' replies queue behind it), at t0.
  const uint64_t before = w.gw.joint[0].time_us;
  for (int k = 0; k < 2 && w.gw.joint[0].time_us == before; ++k) w.tick();
  ASSERT_NE(w.gw.joint[0].time_us, before);
  const float q0 = w.gw.joint[0].q, v0 = w.gw.joint[0].v;
  const uint64_t t0 = w.gw.joint[0].time_us;
  w.run(5);
  const float age = static_cast<float>(w.board.now - kTick - t0) * 1e-6f;
  EXPECT_NEAR(w.gw.q_hat[0], q0 + v0 * age, 1e-5f);
  EXPECT_NEAR(v0, 2.0f, 130.0f / 4095.0f);
}

TEST(Gateway, HostStateAndTelemetryFrames) {
  World w;
  arm(w);
  w.board.tx[kHostBus].clear();
  std::vector<hycol_can_frame> host;
  for (int k = 0; k < 120; ++k) {
    w.tick();
    for (const auto& f : w.board.tx[kHostBus]) host.push_back(f);
  }
  int states = 0, telemetry = 0;
  for (const auto& f : host) {
    if (f.id == w.config.host_state_id) {
      hycol_host_state s;
      ASSERT_EQ(hycol_host_decode_state(&f, &s), HYCOL_CAN_OK);
      EXPECT_EQ(s.state, HYCOL_GW_ARMED);
      EXPECT_EQ(s.count, 6);
      EXPECT_LE(s.joint[0].age_us, w.config.motors[0].period_us + kTick);  // a reply every period
      ++states;
    } else if (f.id == w.config.telemetry_id) {
      EXPECT_EQ(f.data[0], HYCOL_GW_ARMED);
      // The standing robot's distances do not change: the search spread over
      // ticks finds what one pass over every pair finds, per class.
      const uint32_t capsules = hycol_hookquad_f32.capsule_pair_count;
      const uint32_t pairs = capsules + hycol_hookquad_f32.joint_space_pair_count;
      ASSERT_GT(pairs, 2 * HYCOL_GW_TELEMETRY_PAIRS_PER_TICK) << "the search spans ticks";
      const uint32_t bounds[3] = {0, capsules, pairs};
      // (The drives' zero velocity is not exactly 0 in MIT counts: the
      // extrapolated distances move by micrometres, and near-equal pairs
      // may trade places; what is reported is the smallest, to 0.1 mm.)
      for (int k = 0; k < 2; ++k) {
        uint32_t at = bounds[k];
        for (uint32_t p = bounds[k]; p < bounds[k + 1]; ++p)
          if (w.gw.data.distance[p] < w.gw.data.distance[at]) at = p;
        const uint32_t reported = f.data[18 + 4 * k];
        ASSERT_GE(reported, bounds[k]) << "class " << k;
        ASSERT_LT(reported, bounds[k + 1]) << "class " << k;
        EXPECT_NEAR(w.gw.data.distance[reported], w.gw.data.distance[at], 1e-4f) << "class " << k;
        const int16_t n = static_cast<int16_t>(f.data[16 + 4 * k] | (f.data[17 + 4 * k] << 8));
        EXPECT_NEAR(n * 1e-4f, w.gw.data.distance[at], 1.5e-4f) << "class " << k;
      }
      ++telemetry;
    }
  }
  // 12 ms: a state frame every 500 µs (two per 1 ms period), telemetry every 10 ms.
  EXPECT_NEAR(states, 24, 1);
  EXPECT_GE(telemetry, 1);
  EXPECT_LE(telemetry, 2);
}

// Unequal periods (4 to 32 ticks, 91 % of the ticks): every motor gets its
// rate exactly, never two commands in a tick, and a stalled clock restarts
// the phases instead of sending back to back.
TEST(Gateway, UnequalPeriodsKeepEveryRateAndOneCommandPerTick) {
  World w;
  const uint32_t ticks_of[12] = {4, 8, 8, 16, 16, 16, 16, 32, 32, 32, 32, 32};
  for (int m = 0; m < 12; ++m) w.config.motors[m].period_us = ticks_of[m] * kTick;
  w.config.reply_timeout_us = 5000;  // beyond the longest period, 3.2 ms
  ASSERT_EQ(w.init(), 0);
  w.host_flags = HYCOL_HOST_ARM;
  w.run(120);  // every motor's first reply within 32 ticks, then rearm_ticks
  w.host_flags = 0;
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
  int sent[12] = {};
  const int window = 3200;  // 100 periods of the longest
  for (int k = 0; k < window; ++k) {
    w.tick();
    ASSERT_LE(w.last_sent[0].size() + w.last_sent[1].size(), 1u) << "tick " << k;
    for (uint8_t bus = 0; bus < 2; ++bus)
      for (const hycol_can_frame& f : w.last_sent[bus]) {
        const hycol_gw_motor* mo = w.motor_for(bus, static_cast<uint8_t>(f.id));
        ASSERT_NE(mo, nullptr);
        ++sent[mo->joint];
      }
  }
  for (int m = 0; m < 12; ++m) EXPECT_NEAR(sent[m], window / static_cast<int>(ticks_of[m]), 1) << m;
  EXPECT_EQ(w.gw.state, HYCOL_GW_ARMED);
  // 8 ms without a tick (beyond the 5 ms reply timeout): SAFE, and after it
  // one command a tick, the phases started again.
  w.board.now += 8000;
  for (int k = 0; k < 100; ++k) {
    w.tick();
    ASSERT_LE(w.last_sent[0].size() + w.last_sent[1].size(), 1u) << "tick " << k << " after the gap";
  }
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_REPLY_TIMEOUT, 0u);
}

TEST(Gateway, RefusedSendsAreCountedFaults) {
  World w;
  arm(w);
  w.board.refuse_sends = true;
  w.run(3);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_SEND, 0u);
  EXPECT_GT(w.gw.frames_dropped, 0u);
}

}  // namespace

namespace {

// moteus drivers on bus 1 (CAN FD): what a servo answers to a query
// (mode, position, velocity, torque as int16; voltage, temperature, fault as int8).
hycol_can_frame moteus_reply(uint8_t servo, float position_rev, float velocity_rev_s, float torque, uint8_t fault) {
  hycol_can_frame f{};
  f.id = static_cast<uint32_t>(servo) << 8;  // source servo, destination 0
  f.flags = HYCOL_CAN_FD | HYCOL_CAN_BRS | HYCOL_CAN_EXTENDED;
  const int16_t v[4] = {10, static_cast<int16_t>(std::lround(position_rev / 1e-4f)),
                        static_cast<int16_t>(std::lround(velocity_rev_s / 2.5e-4f)),
                        static_cast<int16_t>(std::lround(torque / 0.01f))};
  uint8_t* d = f.data;
  d[0] = 0x24;
  d[1] = 0x04;
  d[2] = 0x00;
  for (int k = 0; k < 4; ++k) {
    d[3 + 2 * k] = static_cast<uint8_t>(static_cast<uint16_t>(v[k]) & 0xFF);
    d[4 + 2 * k] = static_cast<uint8_t>(static_cast<uint16_t>(v[k]) >> 8);
  }
  d[11] = 0x23;
  d[12] = 0x0d;
  d[13] = 24;  // 12 V
  d[14] = 30;  // °C
  d[15] = fault;
  f.len = 16;
  return f;
}

TEST(Gateway, MoteusSafeHoldsThePositionWithDampingScalesAndRelaysWhenArmed) {
  World w;
  w.config.buses[1] = {"can1", 1000000u, 5000000u, 1u};  // moteus speaks CAN FD
  for (uint8_t m = 6; m < 12; ++m) {
    hycol_gw_motor& mo = w.config.motors[m];
    mo.protocol = HYCOL_GW_MOTEUS;
    mo.moteus_kp = 4.0f * 6.2831853f;  // the drive's kp: 4 N·m/rad, in N·m/rev
    mo.moteus_kd = 0.2f * 6.2831853f;
    mo.direction = 1.0f;
  }
  ASSERT_EQ(w.init(), 0);
  // The world's tick answers MIT frames only; answer moteus ones here.
  auto tick = [&](uint8_t fault) {
    w.tick();
    w.board.rx[1].clear();  // drop the MIT-style answers the World made up for bus 1
    for (const hycol_can_frame& f : w.last_sent[1]) {
      const uint8_t servo = static_cast<uint8_t>(f.id & 0x7F);
      ASSERT_NE(f.id & 0x8000u, 0u) << "every moteus command asks for a reply";
      ASSERT_TRUE(f.flags & HYCOL_CAN_FD);
      w.board.rx[1].push_back(moteus_reply(servo, 0.01f, 0.0f, 0.0f, fault));
    }
  };
  for (int k = 0; k < 30; ++k) tick(0);
  ASSERT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS);
  EXPECT_NEAR(w.gw.joint[6].q, 0.01f * 6.2831853f, 1e-4f);
  // Waiting is SAFE's damping: position NaN (int32 0x80000000), kp and kd scale 0.3.
  bool checked = false;
  for (const hycol_can_frame& f : w.last_sent[1]) {
    const uint8_t* d = f.data;
    ASSERT_EQ(d[0], 0x01);  // write int8 x1: mode
    ASSERT_EQ(d[2], 10);    // position mode
    ASSERT_EQ(d[3], 0x0a);  // write int32 x2 from 0x020: position, velocity
    ASSERT_EQ(d[4], 0x20);
    EXPECT_EQ(d[5] | (d[6] << 8) | (d[7] << 16) | (uint32_t(d[8]) << 24), 0x80000000u) << "position NaN";
    ASSERT_EQ(d[13], 0x07);  // write int16 x3 from 0x022: feed-forward, kp scale, kd scale
    ASSERT_EQ(d[14], 0x22);
    const int kp = int16_t(d[17] | (d[18] << 8)), kd = int16_t(d[19] | (d[20] << 8));
    EXPECT_NEAR(kp, 0.3 * 32767, 1.0);
    EXPECT_NEAR(kd, 0.3 * 32767, 1.0);
    checked = true;
  }
  EXPECT_TRUE(checked);
  // Armed: the host's kp 2 N·m/rad over the drive's 4 is a scale of 0.5.
  for (int j = 0; j < 12; ++j) w.host[j] = {0.0f, 0.0f, 2.0f, 0.05f, 0.0f};
  w.host_flags = HYCOL_HOST_ARM;
  for (int k = 0; k < 3; ++k) tick(0);
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
  for (const hycol_can_frame& f : w.last_sent[1]) {
    const uint8_t* d = f.data;
    const int kp = int16_t(d[17] | (d[18] << 8)), kd = int16_t(d[19] | (d[20] << 8));
    EXPECT_NEAR(kp, 0.5 * 32767, 1.0);
    EXPECT_NEAR(kd, 0.25 * 32767, 1.0);
  }
  // A servo reporting a fault trips the gateway.
  tick(33);
  tick(33);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_DRIVER, 0u);
}

// A host stream missing one of its two frames: never armed; and a frame that
// stops once armed trips the host timeout (freshness is the oldest joint
// command's, worked out per host frame).
TEST(Gateway, HalfAHostStreamNeverArmsAndLosingHalfTimesOut) {
  World w;
  ASSERT_EQ(w.init(), 0);
  w.host_frames = 1;  // joints 0..5 only
  w.host_flags = HYCOL_HOST_ARM;
  w.run(60);
  EXPECT_EQ(w.gw.state, HYCOL_GW_WAIT_DRIVERS);
  w.host_frames = 3;
  w.run(5);
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
  w.host_flags = 0;
  w.host_frames = 1;  // joints 6..11 go stale
  const int timeout_ticks = static_cast<int>(w.config.host_timeout_us / kTick);
  w.run(timeout_ticks - 2);
  EXPECT_EQ(w.gw.state, HYCOL_GW_ARMED) << "still inside the timeout";
  w.run(4);
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE);
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_HOST_TIMEOUT, 0u);
}

// Gear ratios, directions and zero offsets (the bundled robots have none):
// the precomputed per-motor factors against the formulas, both ways, both
// protocols. MIT on bus 0, moteus on bus 1, g = 9, alternating directions.
TEST(Gateway, GearedMotorsConvertBothWays) {
  World w;
  w.config.buses[1] = {"can1", 1000000u, 5000000u, 1u};
  const float kTwoPi = 6.2831853f;
  for (uint8_t m = 0; m < 12; ++m) {
    hycol_gw_motor& mo = w.config.motors[m];
    mo.gear_ratio = 9.0f;
    mo.zero_offset = m % 3 == 0 ? 0.3f : -0.2f;
    mo.torque_limit = 2.0f;
    if (m >= 6) {
      mo.protocol = HYCOL_GW_MOTEUS;
      mo.moteus_kp = 50.0f;  // N·m/rev at the motor
      mo.moteus_kd = 2.0f;
    }
  }
  ASSERT_EQ(w.init(), 0);
  for (int j = 0; j < 12; ++j) w.q[j] = 0.05f * static_cast<float>(j % 4) - 0.05f;
  auto tick = [&] {
    w.tick();
    w.board.rx[1].clear();  // moteus answers, motor side in rev
    for (const hycol_can_frame& f : w.last_sent[1]) {
      const hycol_gw_motor* mo = w.motor_for(1, static_cast<uint8_t>(f.id & 0x7F));
      ASSERT_NE(mo, nullptr);
      const float rev = mo->direction * (w.q[mo->joint] - mo->zero_offset) * mo->gear_ratio / kTwoPi;
      w.board.rx[1].push_back(moteus_reply(mo->id, rev, 0.0f, 0.05f, 0));
    }
  };
  w.host_flags = HYCOL_HOST_ARM;
  for (int k = 0; k < 40; ++k) tick();
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
  // Replies to the joint: MIT 16-bit positions (25 rad / 65535 at the motor),
  // moteus 1e-4 rev, both divided by the gear ratio at the joint.
  for (int j = 0; j < 12; ++j) {
    const float step = j < 6 ? 25.0f / 65535.0f : 1e-4f * kTwoPi;
    EXPECT_NEAR(w.gw.joint[j].q, w.q[j], step / 9.0f) << j;
  }
  for (int j = 6; j < 12; ++j) EXPECT_NEAR(w.gw.joint[j].tau, w.config.motors[j].direction * 0.05f * 9.0f, 0.01f * 9.0f) << j;
  for (int j = 0; j < 12; ++j) w.host[j] = {w.q[j] + 0.1f, 0.2f, 30.0f, 0.4f, 0.5f};
  w.host_flags = 0;
  std::vector<hycol_can_frame> sent[2];  // the last period's commands (one motor a tick)
  for (int k = 0; k < 30; ++k) {
    tick();
    for (uint8_t bus = 0; bus < 2 && k >= 18; ++bus)
      sent[bus].insert(sent[bus].end(), w.last_sent[bus].begin(), w.last_sent[bus].end());
  }
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED);
  int mit = 0, moteus = 0;
  for (uint8_t bus = 0; bus < 2; ++bus)
    for (const hycol_can_frame& f : sent[bus]) {
      const hycol_gw_motor* mo = w.motor_for(bus, static_cast<uint8_t>(bus == 0 ? f.id : f.id & 0x7F));
      ASSERT_NE(mo, nullptr);
      const int j = mo->joint;
      const float d = mo->direction, g = mo->gear_ratio;
      const float tau = std::min(2.0f, std::max(-2.0f, w.host[j].tau + w.gw.tau_safety[j]));
      if (bus == 0) {
        if (is_special(f, HYCOL_MIT_ENTER_MOTOR_MODE)) continue;
        const MitCommand c = decode_mit_command(mo->mit, f);
        EXPECT_NEAR(c.p, d * (w.host[j].q - mo->zero_offset) * g, 25.0f / 65535.0f * 1.01f) << j;
        EXPECT_NEAR(c.v, d * w.host[j].v * g, 130.0f / 4095.0f * 1.01f) << j;
        EXPECT_NEAR(c.kp, 30.0f / (g * g), 500.0f / 4095.0f * 1.01f) << j;
        EXPECT_NEAR(c.kd, 0.4f / (g * g), 5.0f / 4095.0f * 1.01f) << j;
        EXPECT_NEAR(c.t, d * tau / g, 36.0f / 4095.0f * 1.01f) << j;
        ++mit;
      } else {
        const uint8_t* b = f.data;
        const auto i32 = [&](int at) {
          return static_cast<int32_t>(static_cast<uint32_t>(b[at]) | (uint32_t(b[at + 1]) << 8) |
                                      (uint32_t(b[at + 2]) << 16) | (uint32_t(b[at + 3]) << 24));
        };
        const auto i16 = [&](int at) { return static_cast<int16_t>(b[at] | (b[at + 1] << 8)); };
        EXPECT_NEAR(i32(5) / 100000.0f, d * (w.host[j].q - mo->zero_offset) * g / kTwoPi, 1e-5f) << j;
        EXPECT_NEAR(i32(9) / 100000.0f, d * w.host[j].v * g / kTwoPi, 1e-5f) << j;
        EXPECT_NEAR(i16(15) / 100.0f, d * tau / g, 0.01f) << j;
        EXPECT_NEAR(i16(17) / 32767.0f, 30.0f / (g * g) * kTwoPi / mo->moteus_kp, 1.0f / 32767.0f) << j;
        EXPECT_NEAR(i16(19) / 32767.0f, 0.4f / (g * g) * kTwoPi / mo->moteus_kd, 1.0f / 32767.0f) << j;
        ++moteus;
      }
    }
  EXPECT_GT(mit, 0);
  EXPECT_GT(moteus, 0);
}

// The soft-board's comparison runs (--safety off): the model still runs, its
// torque is not added.
TEST(Gateway, SafetyTorqueCanBeLeftOutForComparisonRuns) {
  World w;
  arm(w);
  // The front and hind left legs crossed: the safety torque is active.
  const float crossed[12] = {0, 1.2f, -1.0f, 0, 0, 0, 0, -1.3f, 1.9f, 0, 0, 0};
  for (int j = 0; j < 12; ++j) w.q[j] = crossed[j];
  w.run(30);  // every motor answers within a period (12 ticks)
  float largest = 0;
  for (int j = 0; j < 12; ++j) largest = std::max(largest, std::abs(w.gw.tau_safety[j]));
  ASSERT_GT(largest, 0.1f);
  hycol_gw_set_safety_torque(&w.gw, false);
  w.run(2);
  EXPECT_TRUE(w.gw.model_evaluated);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(w.gw.tau_safety[j], 0.0f) << j;
  EXPECT_GT(w.gw.data.active_count, 0u);  // the model still sees the pairs
  hycol_gw_set_safety_torque(&w.gw, true);
  w.run(5);
  largest = 0;
  for (int j = 0; j < 12; ++j) largest = std::max(largest, std::abs(w.gw.tau_safety[j]));
  EXPECT_GT(largest, 0.1f);
}

}  // namespace

// The configurations `hycol generate` wrote from the robots' can: sections
// pass the firmware's own check, carry their tables' hash and a CRC the
// firmware computes alike, and boot into WAIT_DRIVERS.
TEST(Gateway, GeneratedConfigurationsBoot) {
  const struct {
    const hycol_gw_config* config;
    const hycol_model_f32* model;
  } robots[] = {{&hycol_hookquad_gateway, &hycol_hookquad_f32}, {&hycol_solo12_gateway, &hycol_solo12_f32}};
  for (const auto& r : robots) {
    EXPECT_EQ(hycol_gw_config_check(r.config, r.model->joint_count), 0);
    EXPECT_EQ(hycol_gw_config_crc32(r.config), r.config->crc32);
    EXPECT_EQ(hycol_gw_config_verify(r.config, r.model->info), 0);
    hycol_gateway gw{};
    ScriptedBoard board;
    const hycol_board b = board.board();
    ASSERT_EQ(hycol_gw_init(&gw, r.config, r.model), 0);
    hycol_gw_tick(&gw, &b);
    EXPECT_EQ(gw.state, HYCOL_GW_WAIT_DRIVERS) << "faults " << gw.latched;
    EXPECT_EQ(gw.latched, 0u);
  }
  // The tables of one robot and the configuration of the other: refused at BOOT.
  EXPECT_EQ(hycol_gw_config_verify(&hycol_solo12_gateway, hycol_hookquad_f32.info), HYCOL_GW_ERR_HASH);
}
