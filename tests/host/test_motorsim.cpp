// hycol-motorsim's simulated drives (boards/linux-vcan/motorsim/driver.hpp):
// each protocol's behaviour against the drive's formulas, and the real
// gateway (firmware/loop) closing the loop through them on a scripted board
// with a simple joint dynamics: arming, PD tracking through the gear ratios
// and directions, and the drives' own timeouts.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <vector>

#include "driver.hpp"

extern "C" {
#include "hycol/loop/gateway.h"
#include "hycol_gateway_hookquad.h"
#include "hycol_gateway_solo12.h"
#include "hycol_model_hookquad.h"
#include "hycol_model_solo12.h"
}

namespace {

using hycol::motorsim::SimulatedDriver;
constexpr double kTwoPi = 6.283185307179586;

TEST(SimulatedDriver, MitFollowsTheFirmwareAndTimesOutToZeroTorque) {
  const hycol_gw_motor& mo = hycol_hookquad_gateway.motors[3];  // direction -1
  SimulatedDriver d(mo, 0, 5000);
  hycol_can_frame f, reply;
  bool has = false;
  const double q = 0.2, v = -0.5;
  // Outside motor mode a command is answered but ignored: no torque.
  hycol_mit_command c{1.0f, 0.0f, 10.0f, 0.5f, 1.0f};
  ASSERT_EQ(hycol_mit_encode_command(&mo.mit, mo.id, &c, &f), HYCOL_CAN_OK);
  ASSERT_TRUE(d.receive(f, 100, q, v, &reply, &has));
  EXPECT_TRUE(has);
  EXPECT_EQ(d.joint_torque(100, q, v), 0.0);
  ASSERT_EQ(hycol_mit_encode_special(mo.id, HYCOL_MIT_ENTER_MOTOR_MODE, &f), HYCOL_CAN_OK);
  ASSERT_TRUE(d.receive(f, 200, q, v, &reply, &has));
  EXPECT_EQ(d.mode(), SimulatedDriver::Mode::Active);
  // The reply is the joint state, motor side, as the gateway decodes it.
  hycol_mit_reply r;
  ASSERT_EQ(hycol_mit_decode_reply(&mo.mit, mo.id, &reply, &r), HYCOL_CAN_OK);
  EXPECT_NEAR(r.position, mo.direction * q * mo.gear_ratio, 25.0 / 65535);
  EXPECT_NEAR(r.velocity, mo.direction * v * mo.gear_ratio, 130.0 / 4095);
  ASSERT_EQ(hycol_mit_encode_command(&mo.mit, mo.id, &c, &f), HYCOL_CAN_OK);
  ASSERT_TRUE(d.receive(f, 300, q, v, &reply, &has));
  hycol_mit_command got;  // what the drive saw, quantised by the wire
  ASSERT_EQ(hycol_mit_decode_command(&mo.mit, &f, &got), HYCOL_CAN_OK);
  const double theta = mo.direction * q, omega = mo.direction * v;
  const double tau = std::clamp(got.kp * (got.position - theta) + got.kd * (got.velocity - omega) + got.torque,
                                double(mo.mit.t_min), double(mo.mit.t_max));
  EXPECT_NEAR(d.joint_torque(300, q, v), mo.direction * tau, 1e-5);
  EXPECT_NE(d.joint_torque(300, q, v), 0.0);
  EXPECT_NE(d.joint_torque(5300, q, v), 0.0);  // within the timeout
  EXPECT_EQ(d.joint_torque(5301, q, v), 0.0);  // past it: zero torque
  EXPECT_EQ(d.mode(), SimulatedDriver::Mode::Off);
  // Another motor's frame, an FD frame: not this driver's.
  hycol_can_frame other = f;
  other.id = mo.id + 1;
  EXPECT_FALSE(d.receive(other, 400, q, v, &reply, &has));
}

TEST(SimulatedDriver, MoteusScalesHoldsStopsAndTimesOutToDamping) {
  const hycol_gw_config& cfg = hycol_solo12_gateway;
  const hycol_gw_motor& mo = cfg.motors[0];  // gear ratio 9
  SimulatedDriver d(mo, cfg.moteus_source, 0);
  const hycol_moteus_address addr = {cfg.moteus_source, mo.id, 0};
  const hycol_moteus_position_format fmt = HYCOL_GW_MOTEUS_FORMAT;
  hycol_can_frame f, reply;
  bool has = false;
  const double q = 0.1, v = 0.3;
  const hycol_moteus_position_command c{0.2f, 0.1f, 0.05f, 0.5f, 0.8f, 0.02f};
  ASSERT_EQ(hycol_moteus_encode_position(&addr, &c, &fmt, true, &f), HYCOL_CAN_OK);
  ASSERT_TRUE(d.receive(f, 1000, q, v, &reply, &has));
  ASSERT_TRUE(has);
  hycol_moteus_reply r;
  ASSERT_EQ(hycol_moteus_decode_reply(&reply, &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.destination, cfg.moteus_source);
  EXPECT_EQ(r.source, mo.id);
  EXPECT_EQ(r.mode, HYCOL_MOTEUS_MODE_POSITION);
  const double g = mo.gear_ratio, dir = mo.direction;
  const double p = dir * (q - mo.zero_offset) * g / kTwoPi, w = dir * v * g / kTwoPi;
  EXPECT_NEAR(r.position, p, 1e-4);
  // kd scale 0.8 is limited to the kp scale 0.5.
  const double tau_m = mo.moteus_kp * 0.5 * (0.2 - p) + mo.moteus_kd * 0.5 * (0.1 - w) + 0.05;
  const double limit = mo.torque_limit / g;
  EXPECT_NEAR(d.joint_torque(1000, q, v), dir * std::clamp(tau_m, -limit, limit) * g, 1e-3);
  // The watchdog (20 ms): then zero-velocity damping.
  EXPECT_EQ(d.mode(), SimulatedDriver::Mode::Active);
  EXPECT_NEAR(d.joint_torque(22000, q, v), dir * (-double(mo.moteus_kd) * w) * g, 1e-6);
  EXPECT_EQ(d.mode(), SimulatedDriver::Mode::TimedOut);
  // Position NaN: no position term.
  const hycol_moteus_position_command hold{std::nanf(""), 0.0f, 0.0f, 1.0f, 1.0f, 0.0f};
  ASSERT_EQ(hycol_moteus_encode_position(&addr, &hold, &fmt, false, &f), HYCOL_CAN_OK);
  ASSERT_TRUE(d.receive(f, 30000, q, v, &reply, &has));
  EXPECT_FALSE(has);  // no reply asked for
  EXPECT_NEAR(d.joint_torque(30000, q, v), dir * std::clamp(-double(mo.moteus_kd) * w, -limit, limit) * g, 1e-4);
  // Stop: no torque.
  ASSERT_EQ(hycol_moteus_encode_stop(&addr, true, &f), HYCOL_CAN_OK);
  ASSERT_TRUE(d.receive(f, 31000, q, v, &reply, &has));
  EXPECT_EQ(d.mode(), SimulatedDriver::Mode::Stopped);
  EXPECT_EQ(d.joint_torque(31000, q, v), 0.0);
}

// The gateway and the drives on a scripted board: frames go from one to the
// other within the tick; each joint is an inertia with friction.
struct ClosedLoop {
  const hycol_gw_config& config;
  const hycol_model_f32& model;
  hycol_gateway gw{};
  std::vector<SimulatedDriver> drivers;
  std::deque<hycol_can_frame> rx[HYCOL_GW_MAX_BUSES];
  std::vector<hycol_can_frame> tx[HYCOL_GW_MAX_BUSES];
  std::uint64_t now = 0;
  double q[HYCOL_GW_MAX_MOTORS] = {}, v[HYCOL_GW_MAX_MOTORS] = {};
  hycol_host_joint_command host[HYCOL_GW_MAX_MOTORS] = {};
  std::uint8_t host_flags = 0;
  bool mute = false;  // the drives stop answering

  ClosedLoop(const hycol_gw_config& c, const hycol_model_f32& m) : config(c), model(m) {
    for (std::uint32_t k = 0; k < c.motor_count; ++k) drivers.emplace_back(c.motors[k], c.moteus_source, 5000);
  }
  hycol_board board() {
    hycol_board b{};
    b.context = this;
    b.send = [](void* ctx, std::uint8_t bus, const hycol_can_frame* f) -> std::int32_t {
      static_cast<ClosedLoop*>(ctx)->tx[bus].push_back(*f);
      return 0;
    };
    b.receive = [](void* ctx, std::uint8_t bus, hycol_can_frame* f) -> std::int32_t {
      auto* s = static_cast<ClosedLoop*>(ctx);
      if (s->rx[bus].empty()) return 0;
      *f = s->rx[bus].front();
      s->rx[bus].pop_front();
      return 1;
    };
    b.now_us = [](void* ctx) { return static_cast<ClosedLoop*>(ctx)->now; };
    b.watchdog_kick = [](void*) {};
    b.fault_output = [](void*, bool) {};
    return b;
  }
  void tick() {
    if (now % 1000 == 0) {  // the controller at 1 kHz
      for (std::uint8_t first = 0; first < config.motor_count; first += 6) {
        hycol_host_command c{};
        c.first = first;
        c.count = 6;
        c.flags = host_flags;
        for (int k = 0; k < 6; ++k) c.joint[k] = host[first + k];
        hycol_can_frame f;
        ASSERT_EQ(hycol_host_encode_command(&c, config.host_command_id, &f), HYCOL_CAN_OK);
        rx[config.host_bus].push_back(f);
      }
    }
    const hycol_board b = board();
    hycol_gw_tick(&gw, &b);
    for (std::uint8_t bus = 0; bus < config.bus_count; ++bus) {
      if (bus == config.host_bus) {
        tx[bus].clear();
        continue;
      }
      for (const hycol_can_frame& f : tx[bus])
        for (SimulatedDriver& d : drivers) {
          if (d.motor().bus != bus) continue;
          hycol_can_frame reply;
          bool has = false;
          const int j = d.motor().joint;
          if (d.receive(f, now, q[j], v[j], &reply, &has) && has && !mute) rx[bus].push_back(reply);
        }
      tx[bus].clear();
    }
    // 100 µs of joint dynamics: I = 0.002 kg·m², viscous friction 0.01 N·m·s/rad.
    for (SimulatedDriver& d : drivers) {
      const int j = d.motor().joint;
      const double a = (d.joint_torque(now, q[j], v[j]) - 0.01 * v[j]) / 0.002;
      v[j] += a * 1e-4;
      q[j] += v[j] * 1e-4;
    }
    now += config.tick_us;
  }
  void run(int ticks) {
    for (int k = 0; k < ticks; ++k) tick();
  }
};

void tracks_a_pose(const hycol_gw_config& config, const hycol_model_f32& model) {
  ClosedLoop w(config, model);
  ASSERT_EQ(hycol_gw_init(&w.gw, &config, &model), 0);
  w.host_flags = HYCOL_HOST_ARM;
  w.run(3000);
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED) << "faults 0x" << std::hex << w.gw.latched;
  w.host_flags = 0;
  // A standing pose away from every collision: the legs' knees bent a little.
  for (std::uint32_t j = 0; j < config.motor_count; ++j) w.host[j] = {j % 3 == 2 ? -0.3f : 0.0f, 0.0f, 3.0f, 0.05f, 0.0f};
  w.run(10000);  // 1 s
  ASSERT_EQ(w.gw.state, HYCOL_GW_ARMED) << "faults 0x" << std::hex << w.gw.latched;
  for (std::uint32_t j = 0; j < config.motor_count; ++j) EXPECT_NEAR(w.q[j], w.host[j].q, 0.02) << j;
  // The drives stop answering: SAFE within the reply timeout, and the drives,
  // no longer commanded, fall back to their own timeout behaviour.
  w.mute = true;
  const int limit = static_cast<int>(config.reply_timeout_us / config.tick_us) + 2;
  int ticks = 0;
  while (w.gw.state == HYCOL_GW_ARMED && ticks < limit) {
    w.tick();
    ++ticks;
  }
  EXPECT_EQ(w.gw.state, HYCOL_GW_SAFE) << ticks;
  EXPECT_NE(w.gw.latched & HYCOL_GW_FAULT_REPLY_TIMEOUT, 0u);
}

TEST(MotorSimLoop, HookquadArmsAndTracksThroughMitDrives) { tracks_a_pose(hycol_hookquad_gateway, hycol_hookquad_f32); }
TEST(MotorSimLoop, Solo12ArmsAndTracksThroughGearedMoteusDrives) {
  tracks_a_pose(hycol_solo12_gateway, hycol_solo12_f32);
}

}  // namespace
