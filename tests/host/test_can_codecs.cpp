// The gateway's motor-driver CAN codecs (firmware/can) against golden frames:
// MIT mode worked out by hand from the mini-cheetah quantisation, moteus from
// the example of https://mjbots.github.io/moteus/protocol/can.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hycol/can/frame.h"
#include "hycol/can/mit.h"
#include "hycol/can/moteus.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Bytes from_hex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  return out;
}

Bytes payload(const hycol_can_frame& f) { return Bytes(f.data, f.data + f.len); }

hycol_can_frame frame_of(const Bytes& bytes, std::uint32_t id = 0) {
  hycol_can_frame f{};
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  if (!bytes.empty()) std::memcpy(f.data, bytes.data(), bytes.size());
  return f;
}

// A frame filled with a pattern, to show a failed call left it alone.
hycol_can_frame sentinel_frame() {
  hycol_can_frame f;
  std::memset(&f, 0xA5, sizeof f);
  return f;
}

// Every field and all 64 data bytes (not the struct's padding).
bool same_frame(const hycol_can_frame& a, const hycol_can_frame& b) {
  return a.id == b.id && a.len == b.len && a.flags == b.flags && std::memcmp(a.data, b.data, sizeof a.data) == 0;
}

bool untouched(const hycol_can_frame& f) {
  const hycol_can_frame s = sentinel_frame();
  return std::memcmp(&f, &s, sizeof f) == 0;
}

// ---- frame.h ------------------------------------------------------------

TEST(CanFrame, FdLengths) {
  const std::uint32_t valid[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::uint32_t len = 0; len <= 70; ++len) {
    bool expected = false;
    for (std::uint32_t v : valid) expected = expected || v == len;
    EXPECT_EQ(hycol_can_fd_len_ok(len), expected) << len;
    const std::uint8_t rounded = hycol_can_fd_round_len(len);
    if (len > 64) {
      EXPECT_EQ(rounded, 0u);
    } else {
      EXPECT_TRUE(hycol_can_fd_len_ok(rounded));
      EXPECT_GE(rounded, len);
      EXPECT_TRUE(rounded == len || !hycol_can_fd_len_ok(rounded - 1u) || rounded - 1u < len) << len;
    }
  }
  EXPECT_EQ(hycol_can_fd_round_len(9), 12u);
  EXPECT_EQ(hycol_can_fd_round_len(25), 32u);
  EXPECT_EQ(hycol_can_fd_round_len(33), 48u);
  EXPECT_EQ(hycol_can_fd_round_len(49), 64u);
}

// ---- MIT ----------------------------------------------------------------

// AK80-9: p +-12.5 rad, v +-50 rad/s, kp 0..500, kd 0..5, t +-18 N*m.
const hycol_mit_ranges& ak() { return hycol_mit_ranges_ak80_9; }

Bytes mit_encode(const hycol_mit_command& c) {
  hycol_can_frame f = sentinel_frame();
  EXPECT_EQ(hycol_mit_encode_command(&ak(), 1, &c, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.id, 1u);
  EXPECT_EQ(f.flags, 0u);
  EXPECT_EQ(f.len, 8u);
  return payload(f);
}

TEST(CanMit, GoldenCommands) {
  // Mid-scale codes: p 12.5*65535/25 = 32767.5 -> 32767 (0x7FFF); v, t
  // 2047.5 -> 2047 (0x7FF); kp = kd = 0.
  EXPECT_EQ(mit_encode({0.0f, 0.0f, 0.0f, 0.0f, 0.0f}), from_hex("7fff7ff0000007ff"));
  // Range ends: every code 0, every code all ones.
  EXPECT_EQ(mit_encode({-12.5f, -50.0f, 0.0f, 0.0f, -18.0f}), from_hex("0000000000000000"));
  EXPECT_EQ(mit_encode({12.5f, 50.0f, 500.0f, 5.0f, 18.0f}), from_hex("ffffffffffffffff"));
  // p 13.5*65535/25 = 35388.9 -> 0x8A3C; v 48*4095/100 = 1965.6 -> 0x7AD;
  // kp 50*4095/500 = 409.5 -> 0x199; kd 4095/5 = 819 -> 0x333;
  // t 21*4095/36 = 2388.75 -> 0x954.
  EXPECT_EQ(mit_encode({1.0f, -2.0f, 50.0f, 1.0f, 3.0f}), from_hex("8a3c7ad199333954"));
  // Beyond the ranges: clamped to p max, v min, kp max, kd min, t max.
  EXPECT_EQ(mit_encode({100.0f, -1000.0f, 1.0e6f, -3.0f, 50.0f}), from_hex("ffff000fff000fff"));
}

TEST(CanMit, ZeroTorqueIsHalfAStepBelowZero) {
  // (0 + 18) * 4095 / 36 = 2047.5, truncated to 2047 = 0x7FF.
  const Bytes b = mit_encode({0.0f, 0.0f, 0.0f, 0.0f, 0.0f});
  EXPECT_EQ(((b[6] & 0xF) << 8) | b[7], 2047);
  // Decoded: 2047 * 36 / 4095 - 18 = -18/4095 = -0.0043956 N*m.
  const hycol_can_frame reply = frame_of(from_hex("017fff7ff7ff0000"));
  hycol_mit_reply r{};
  ASSERT_EQ(hycol_mit_decode_reply(&ak(), 1, &reply, &r), HYCOL_CAN_OK);
  // Exactly: 2047 * 36 / 4095 - 18 = -18/4095 = -0.0043956 N*m. In float the
  // quotient rounds to 17.9956036 (ulp 1.9e-6 at 18), so the decoder gives
  // -0.0043964386, bit for bit, on every target that does not contract.
  EXPECT_NEAR(r.torque, -18.0 / 4095.0, 1e-6);
  EXPECT_EQ(r.torque, -0.0043964385986328125f);
  EXPECT_LT(r.torque, 0.0f);
  EXPECT_NEAR(r.velocity, -100.0 / 8190.0, 1e-5);   // also half a step below 0
  EXPECT_NEAR(r.position, -25.0 / 131070.0, 1e-6);
}

TEST(CanMit, NonFiniteRefusedOutputUntouched) {
  const float bad[] = {kNan, kInf, -kInf};
  for (float x : bad) {
    for (int field = 0; field < 5; ++field) {
      float v[5] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
      v[field] = x;
      const hycol_mit_command c{v[0], v[1], v[2], v[3], v[4]};
      hycol_can_frame f = sentinel_frame();
      EXPECT_EQ(hycol_mit_encode_command(&ak(), 1, &c, &f), HYCOL_CAN_ERR_NOT_FINITE) << field;
      EXPECT_TRUE(untouched(f));
    }
  }
}

TEST(CanMit, CommandThatWouldBeASpecialFrameIsRefused) {
  // t = 17.99: 35.99 * 4095 / 36 = 4093.86 -> 0xFFD; with p, v, kp, kd at
  // their maxima the bytes are FF..FF FD, "exit motor mode".
  hycol_can_frame f = sentinel_frame();
  const hycol_mit_command c{12.5f, 50.0f, 500.0f, 5.0f, 17.99f};
  EXPECT_EQ(hycol_mit_encode_command(&ak(), 1, &c, &f), HYCOL_CAN_ERR_RESERVED);
  EXPECT_TRUE(untouched(f));
  // One step lower in kd and the frame is an ordinary command.
  const hycol_mit_command ok{12.5f, 50.0f, 500.0f, 4.99f, 17.99f};
  EXPECT_EQ(hycol_mit_encode_command(&ak(), 1, &ok, &f), HYCOL_CAN_OK);
}

TEST(CanMit, ArgumentsChecked) {
  const hycol_mit_command c{};
  hycol_can_frame f = sentinel_frame();
  EXPECT_EQ(hycol_mit_encode_command(&ak(), 0, &c, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(hycol_mit_encode_command(nullptr, 1, &c, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(hycol_mit_encode_command(&ak(), 1, nullptr, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(hycol_mit_encode_command(&ak(), 1, &c, nullptr), HYCOL_CAN_ERR_ARGUMENT);
  hycol_mit_ranges r = ak();
  r.p_min = r.p_max;
  EXPECT_EQ(hycol_mit_encode_command(&r, 1, &c, &f), HYCOL_CAN_ERR_ARGUMENT);
  r = ak();
  r.kd_max = kNan;
  EXPECT_EQ(hycol_mit_encode_command(&r, 1, &c, &f), HYCOL_CAN_ERR_ARGUMENT);
  r = ak();
  r.kp_max = 0.0f;
  EXPECT_EQ(hycol_mit_encode_command(&r, 1, &c, &f), HYCOL_CAN_ERR_ARGUMENT);
  r = ak();
  r.reply = static_cast<hycol_mit_reply_format>(7);
  EXPECT_EQ(hycol_mit_encode_command(&r, 1, &c, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_TRUE(untouched(f));
}

// The gateway checks its ranges once (hycol_gw_config_check) with the codec's
// own test and then uses the calls that skip it per frame: the test must
// refuse what the checked calls refuse, and the two kinds of call agree.
TEST(CanMit, RangesValidIsTheCodecsCheck) {
  EXPECT_TRUE(hycol_mit_ranges_valid(&ak()));
  EXPECT_TRUE(hycol_mit_ranges_valid(&hycol_mit_ranges_mini_cheetah));
  EXPECT_FALSE(hycol_mit_ranges_valid(nullptr));
  {
    hycol_mit_ranges r = ak();
    r.p_min = r.p_max;  // an empty span
    EXPECT_FALSE(hycol_mit_ranges_valid(&r));
    r = ak();
    r.t_min = 20.0f;  // min above max
    EXPECT_FALSE(hycol_mit_ranges_valid(&r));
    r = ak();
    r.kp_max = 0.0f;
    EXPECT_FALSE(hycol_mit_ranges_valid(&r));
    r = ak();
    r.kd_max = -1.0f;
    EXPECT_FALSE(hycol_mit_ranges_valid(&r));
    r = ak();
    r.reply = static_cast<hycol_mit_reply_format>(7);
    EXPECT_FALSE(hycol_mit_ranges_valid(&r));
  }
  const float ends[] = {kNan, kInf, -kInf, 2e30f, -2e30f};
  for (int field = 0; field < 8; ++field) {
    for (float bad : ends) {
      hycol_mit_ranges r = ak();
      float* f[8] = {&r.p_min, &r.p_max, &r.v_min, &r.v_max, &r.kp_max, &r.kd_max, &r.t_min, &r.t_max};
      *f[field] = bad;
      const hycol_mit_command c{};
      hycol_can_frame out = sentinel_frame();
      EXPECT_FALSE(hycol_mit_ranges_valid(&r)) << field << " " << bad;
      EXPECT_EQ(hycol_mit_encode_command(&r, 1, &c, &out), HYCOL_CAN_ERR_ARGUMENT) << field;
    }
  }
  std::uint32_t seed = 99u;
  for (int k = 0; k < 500; ++k) {
    seed = seed * 1664525u + 1013904223u;
    const float x = static_cast<float>(seed >> 8) / 16777216.0f * 40.0f - 20.0f;
    const hycol_mit_command c{x, -x, std::abs(x) * 20.0f, std::abs(x) * 0.2f, 0.7f * x};
    hycol_can_frame a = sentinel_frame(), b = sentinel_frame();
    ASSERT_EQ(hycol_mit_encode_command(&ak(), 3, &c, &a), hycol_mit_encode_command_prevalidated(&ak(), 3, &c, &b));
    ASSERT_TRUE(same_frame(a, b)) << k;
    hycol_mit_reply ra{}, rb{};
    a.data[0] = 3;
    a.len = static_cast<std::uint8_t>(ak().reply);
    ASSERT_EQ(hycol_mit_decode_reply(&ak(), 3, &a, &ra), hycol_mit_decode_reply_prevalidated(&ak(), 3, &a, &rb));
    ASSERT_EQ(ra.motor_id, rb.motor_id) << k;  // field by field: the struct has padding
    ASSERT_EQ(ra.position, rb.position) << k;
    ASSERT_EQ(ra.velocity, rb.velocity) << k;
    ASSERT_EQ(ra.torque, rb.torque) << k;
    ASSERT_EQ(ra.has_status, rb.has_status) << k;
    ASSERT_EQ(ra.temperature_raw, rb.temperature_raw) << k;
    ASSERT_EQ(ra.error, rb.error) << k;
  }
}

TEST(CanMit, Reply6And8) {
  // Codes of the mid-scale command above: p 0x8A3C, v 0x7AD, t 0x954.
  hycol_mit_ranges r6 = ak();
  r6.reply = HYCOL_MIT_REPLY_6;
  hycol_mit_reply r{};
  const hycol_can_frame six = frame_of(from_hex("018a3c7ad954"));
  ASSERT_EQ(hycol_mit_decode_reply(&r6, 1, &six, &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.motor_id, 1u);
  EXPECT_NEAR(r.position, 35388.0 * 25.0 / 65535.0 - 12.5, 2e-6);  // 0.9996567
  EXPECT_NEAR(r.velocity, 1965.0 * 100.0 / 4095.0 - 50.0, 1e-5);   // -2.0146520
  EXPECT_NEAR(r.torque, 2388.0 * 36.0 / 4095.0 - 18.0, 1e-5);      // 2.9934066
  EXPECT_EQ(r.has_status, 0u);
  EXPECT_EQ(r.temperature_raw, 0u);
  EXPECT_EQ(r.error, 0u);

  const hycol_can_frame eight = frame_of(from_hex("018a3c7ad9542800"));
  ASSERT_EQ(hycol_mit_decode_reply(&ak(), 1, &eight, &r), HYCOL_CAN_OK);
  EXPECT_NEAR(r.position, 0.9996567, 2e-6);
  EXPECT_EQ(r.has_status, 1u);
  EXPECT_EQ(r.temperature_raw, 0x28u);
  EXPECT_EQ(hycol_mit_temperature_c(r.temperature_raw), 40);
  EXPECT_EQ(r.error, HYCOL_MIT_ERROR_NONE);

  const hycol_can_frame hot = frame_of(from_hex("018a3c7ad954ec01"));
  ASSERT_EQ(hycol_mit_decode_reply(&ak(), 1, &hot, &r), HYCOL_CAN_OK);
  EXPECT_EQ(hycol_mit_temperature_c(r.temperature_raw), -20);
  EXPECT_EQ(r.error, HYCOL_MIT_ERROR_OVER_TEMPERATURE);
}

TEST(CanMit, ReplyRejected) {
  hycol_mit_reply r{};
  r.motor_id = 99;
  const hycol_mit_reply before = r;
  const hycol_can_frame six = frame_of(from_hex("018a3c7ad954"));
  EXPECT_EQ(hycol_mit_decode_reply(&ak(), 1, &six, &r), HYCOL_CAN_ERR_LENGTH);  // AK: 8 bytes
  const hycol_can_frame eight = frame_of(from_hex("028a3c7ad9542800"));
  EXPECT_EQ(hycol_mit_decode_reply(&ak(), 1, &eight, &r), HYCOL_CAN_ERR_MOTOR_ID);
  const hycol_can_frame seven = frame_of(from_hex("018a3c7ad95428"));
  EXPECT_EQ(hycol_mit_decode_reply(&ak(), 1, &seven, &r), HYCOL_CAN_ERR_LENGTH);
  EXPECT_EQ(hycol_mit_decode_reply(&ak(), 1, nullptr, &r), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(std::memcmp(&r, &before, sizeof r), 0);
}

TEST(CanMit, RoundTripWithinOneStep) {
  const float steps[3] = {25.0f / 65535.0f, 100.0f / 4095.0f, 36.0f / 4095.0f};
  for (int i = 0; i <= 200; ++i) {
    const float s = -1.0f + 0.01f * static_cast<float>(i);
    const hycol_mit_command c{12.5f * s, 50.0f * s, 250.0f, 2.5f, 18.0f * s};
    const Bytes b = mit_encode(c);
    // The motor reports the commanded codes: p from bytes 0-1, v from 2-3,
    // t from 6-7, repacked into the reply layout.
    const std::uint32_t p = (b[0] << 8) | b[1];
    const std::uint32_t v = (b[2] << 4) | (b[3] >> 4);
    const std::uint32_t t = ((b[6] & 0xFu) << 8) | b[7];
    const Bytes reply = {1,
                         static_cast<std::uint8_t>(p >> 8),
                         static_cast<std::uint8_t>(p & 0xFF),
                         static_cast<std::uint8_t>(v >> 4),
                         static_cast<std::uint8_t>(((v & 0xF) << 4) | (t >> 8)),
                         static_cast<std::uint8_t>(t & 0xFF),
                         30,
                         0};
    const hycol_can_frame f = frame_of(reply);
    hycol_mit_reply r{};
    ASSERT_EQ(hycol_mit_decode_reply(&ak(), 1, &f, &r), HYCOL_CAN_OK);
    const float in[3] = {c.position, c.velocity, c.torque};
    const float out[3] = {r.position, r.velocity, r.torque};
    for (int k = 0; k < 3; ++k) {
      // Truncation: never above the input (float slack), less than a step below.
      EXPECT_LE(out[k], in[k] + 1e-5f) << i << " " << k;
      EXPECT_GT(out[k], in[k] - steps[k] - 1e-5f) << i << " " << k;
    }
  }
}

// The driver's side: a reply read back by the gateway's decoder, a command
// read back by the driver, both within one code step; specials refused.
TEST(CanMit, DriverSideRoundTrips) {
  for (const hycol_mit_ranges* r : {&hycol_mit_ranges_mini_cheetah, &hycol_mit_ranges_ak80_9}) {
    hycol_mit_reply sent{};
    sent.motor_id = 7;
    sent.position = 1.234f;
    sent.velocity = -3.5f;
    sent.torque = 2.25f;
    sent.temperature_raw = 40;
    sent.error = HYCOL_MIT_ERROR_OVER_CURRENT;
    hycol_can_frame f{};
    ASSERT_EQ(hycol_mit_encode_reply(r, &sent, &f), HYCOL_CAN_OK);
    EXPECT_EQ(f.len, static_cast<uint8_t>(r->reply));
    hycol_mit_reply got{};
    ASSERT_EQ(hycol_mit_decode_reply(r, 7, &f, &got), HYCOL_CAN_OK);
    EXPECT_NEAR(got.position, sent.position, (r->p_max - r->p_min) / 65535.0f);
    EXPECT_NEAR(got.velocity, sent.velocity, (r->v_max - r->v_min) / 4095.0f);
    EXPECT_NEAR(got.torque, sent.torque, (r->t_max - r->t_min) / 4095.0f);
    EXPECT_EQ(got.error, r->reply == HYCOL_MIT_REPLY_8 ? HYCOL_MIT_ERROR_OVER_CURRENT : 0);
    sent.torque = NAN;
    EXPECT_EQ(hycol_mit_encode_reply(r, &sent, &f), HYCOL_CAN_ERR_NOT_FINITE);

    const hycol_mit_command c{-0.75f, 10.0f, 40.0f, 1.5f, -4.0f};
    ASSERT_EQ(hycol_mit_encode_command(r, 7, &c, &f), HYCOL_CAN_OK);
    hycol_mit_command back{};
    ASSERT_EQ(hycol_mit_decode_command(r, &f, &back), HYCOL_CAN_OK);
    EXPECT_NEAR(back.position, c.position, (r->p_max - r->p_min) / 65535.0f);
    EXPECT_NEAR(back.velocity, c.velocity, (r->v_max - r->v_min) / 4095.0f);
    EXPECT_NEAR(back.kp, c.kp, r->kp_max / 4095.0f);
    EXPECT_NEAR(back.kd, c.kd, r->kd_max / 4095.0f);
    EXPECT_NEAR(back.torque, c.torque, (r->t_max - r->t_min) / 4095.0f);
    ASSERT_EQ(hycol_mit_encode_special(7, HYCOL_MIT_ENTER_MOTOR_MODE, &f), HYCOL_CAN_OK);
    EXPECT_EQ(hycol_mit_decode_command(r, &f, &back), HYCOL_CAN_ERR_RESERVED);
    f.len = 6;
    EXPECT_EQ(hycol_mit_decode_command(r, &f, &back), HYCOL_CAN_ERR_LENGTH);
  }
}

TEST(CanMit, SpecialFrames) {
  const struct {
    hycol_mit_special which;
    const char* hex;
  } cases[] = {{HYCOL_MIT_ENTER_MOTOR_MODE, "fffffffffffffffc"},
               {HYCOL_MIT_EXIT_MOTOR_MODE, "fffffffffffffffd"},
               {HYCOL_MIT_SET_ZERO, "fffffffffffffffe"}};
  for (const auto& c : cases) {
    hycol_can_frame f = sentinel_frame();
    ASSERT_EQ(hycol_mit_encode_special(3, c.which, &f), HYCOL_CAN_OK);
    EXPECT_EQ(f.id, 3u);
    EXPECT_EQ(f.flags, 0u);
    EXPECT_EQ(payload(f), from_hex(c.hex));
    hycol_mit_special got = HYCOL_MIT_SET_ZERO;
    ASSERT_EQ(hycol_mit_decode_special(&f, &got), HYCOL_CAN_OK);
    EXPECT_EQ(got, c.which);
  }
  hycol_mit_special got = HYCOL_MIT_ENTER_MOTOR_MODE;
  const hycol_can_frame all_ones = frame_of(from_hex("ffffffffffffffff"));
  EXPECT_EQ(hycol_mit_decode_special(&all_ones, &got), HYCOL_CAN_ERR_NOT_SPECIAL);
  const hycol_can_frame fb = frame_of(from_hex("fffffffffffffffb"));
  EXPECT_EQ(hycol_mit_decode_special(&fb, &got), HYCOL_CAN_ERR_NOT_SPECIAL);
  const hycol_can_frame command = frame_of(from_hex("7fff7ff0000007ff"));
  EXPECT_EQ(hycol_mit_decode_special(&command, &got), HYCOL_CAN_ERR_NOT_SPECIAL);
  const hycol_can_frame shorter = frame_of(from_hex("fffffffffffc"));
  EXPECT_EQ(hycol_mit_decode_special(&shorter, &got), HYCOL_CAN_ERR_LENGTH);
  EXPECT_EQ(got, HYCOL_MIT_ENTER_MOTOR_MODE);
  hycol_can_frame f = sentinel_frame();
  EXPECT_EQ(hycol_mit_encode_special(1, static_cast<hycol_mit_special>(0xFB), &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(hycol_mit_encode_special(0, HYCOL_MIT_SET_ZERO, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_TRUE(untouched(f));
}

// ---- moteus -------------------------------------------------------------

constexpr hycol_moteus_address kHostToServo1{0, 1, 0};
constexpr std::uint8_t kFdBrsExt = HYCOL_CAN_FD | HYCOL_CAN_BRS | HYCOL_CAN_EXTENDED;

hycol_moteus_position_format format16() {
  return {HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16,
          HYCOL_MOTEUS_IGNORE, HYCOL_MOTEUS_IGNORE, HYCOL_MOTEUS_IGNORE};
}

TEST(CanMoteus, DocumentedCommand) {
  // The doc's values: position 0x0060 = 96 * 0.0001 rev (3.456 deg), velocity
  // 0x0120 = 288 * 0.00025 rev/s (25.92 dps), feedforward 0xff50 = -176 *
  // 0.01 N*m (the doc prints "1.76": the sign is lost there).
  const hycol_moteus_position_command c{0.0096f, 0.072f, -1.76f, 1.0f, 1.0f, 0.0f};
  const hycol_moteus_position_format fmt = format16();
  hycol_can_frame f = sentinel_frame();
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, true, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a07206000200150ff140400130d"));
  EXPECT_EQ(f.len, 16u);  // already an FD length: no padding
  EXPECT_EQ(f.id, 0x8001u);  // "can send 8001 ..."
  EXPECT_EQ(f.flags, kFdBrsExt);
}

TEST(CanMoteus, DocumentedReply) {
  // "rcv 100 2404000a005000000170ff230d181400": from servo 1 to host 0;
  // mode 10, position 80 * 0.0001 rev (2.88 deg), velocity 256 * 0.00025
  // rev/s (23.04 dps), torque -144 * 0.01 N*m, voltage 0x18 * 0.5 V,
  // temperature 0x14 * 1 C, fault 0.
  const hycol_can_frame f = frame_of(from_hex("2404000a005000000170ff230d181400"), 0x100);
  hycol_moteus_reply r{};
  ASSERT_EQ(hycol_moteus_decode_reply(&f, &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.source, 1u);
  EXPECT_EQ(r.destination, 0u);
  EXPECT_EQ(r.can_prefix, 0u);
  EXPECT_EQ(r.present, 0x7Fu);
  EXPECT_EQ(r.mode, HYCOL_MOTEUS_MODE_POSITION);
  EXPECT_FLOAT_EQ(r.position, 0.008f);
  EXPECT_FLOAT_EQ(r.velocity, 0.064f);
  EXPECT_FLOAT_EQ(r.torque, -1.44f);
  EXPECT_FLOAT_EQ(r.voltage, 12.0f);
  EXPECT_FLOAT_EQ(r.temperature, 20.0f);
  EXPECT_EQ(r.fault, 0);
}

// The servo's side builds the documented reply byte for byte.
TEST(CanMoteus, EncodedReplyIsTheDocumentedOne) {
  hycol_moteus_reply r{};
  r.mode = HYCOL_MOTEUS_MODE_POSITION;
  r.position = 0.008f;
  r.velocity = 0.064f;
  r.torque = -1.44f;
  r.voltage = 12.0f;
  r.temperature = 20.0f;
  r.fault = 0;
  const hycol_moteus_address servo1_to_host{1, 0, 0};
  hycol_can_frame f{};
  ASSERT_EQ(hycol_moteus_encode_reply(&servo1_to_host, &r, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("2404000a005000000170ff230d181400"));
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_EQ(f.len, 16u);
  r.torque = INFINITY;
  EXPECT_EQ(hycol_moteus_encode_reply(&servo1_to_host, &r, &f), HYCOL_CAN_ERR_NOT_FINITE);
  r.torque = 0.0f;
  r.position = NAN;  // a drive without a position says so with the NaN integer
  ASSERT_EQ(hycol_moteus_encode_reply(&servo1_to_host, &r, &f), HYCOL_CAN_OK);
  hycol_moteus_reply back{};
  ASSERT_EQ(hycol_moteus_decode_reply(&f, &back), HYCOL_CAN_OK);
  EXPECT_TRUE(std::isnan(back.position));
  r.mode = 300;
  EXPECT_EQ(hycol_moteus_encode_reply(&servo1_to_host, &r, &f), HYCOL_CAN_ERR_RANGE);
}

TEST(CanMoteus, TruncationWouldMissTheDocumentedCount) {
  // Why the encoder rounds: in float 0.0096f * 10000 is 96.0000076 and
  // rounds to 96 either way, but the double quotient moteus's libraries
  // truncate, 0.0096 / 0.0001, is 95.99999999999999.
  EXPECT_LT(0.0096 / 0.0001, 96.0);
  const hycol_moteus_position_command c{-0.0096f, 0.0f, 0.0f, 1.0f, 1.0f, 0.0f};
  const hycol_moteus_position_format fmt = format16();
  hycol_can_frame f{};
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a0720a0ff00000000" "50"));  // -96 = 0xffa0
  EXPECT_EQ(f.id, 0x0001u);
  EXPECT_EQ(f.flags, HYCOL_CAN_FD | HYCOL_CAN_BRS);  // fits 11 bits: standard id
  EXPECT_EQ(f.len, 11u + 1u);  // 11 bytes, padded to 12
  EXPECT_EQ(f.data[11], 0x50u);
}

TEST(CanMoteus, PositionNanHoldsCurrentPosition) {
  hycol_moteus_position_command c{kNan, 0.0f, 0.0f, 1.0f, 1.0f, 0.0f};
  hycol_moteus_position_format fmt = format16();
  hycol_can_frame f{};
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a0720008000000000" "50"));
  fmt.position = HYCOL_MOTEUS_INT8;
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a012080" "06210000" "0000"));
  fmt.position = HYCOL_MOTEUS_INT32;
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a092000000080" "06210000" "0000" "50"));
  fmt.position = HYCOL_MOTEUS_F32;
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a0d200000c07f" "06210000" "0000" "50"));

  // Only position may be NaN, and no register may be infinite.
  fmt = format16();
  const hycol_moteus_position_command bad[] = {{kInf, 0, 0, 1, 1, 0},  {-kInf, 0, 0, 1, 1, 0},
                                               {0, kNan, 0, 1, 1, 0},  {0, 0, kNan, 1, 1, 0},
                                               {0, kInf, 0, 1, 1, 0},  {0, 0, -kInf, 1, 1, 0}};
  for (const auto& b : bad) {
    hycol_can_frame s = sentinel_frame();
    EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, &b, &fmt, true, &s), HYCOL_CAN_ERR_NOT_FINITE);
    EXPECT_TRUE(untouched(s));
  }
}

TEST(CanMoteus, FullCommandVaruintCountAndPadding) {
  // Five int16 registers 0x020..0x024: one subframe, count 5 as a varuint
  // (04 05 20); the watchdog at 0x027 is not adjacent: its own (05 27).
  //   position -0.25 rev    -> -2500  = 0xf63c
  //   velocity 0.5 rev/s    ->  2000  = 0x07d0
  //   torque   0.3 N*m      ->    30  = 0x001e
  //   kp scale 0.5          -> 16383.5 rounds to 16384 = 0x4000
  //   kd scale 0.25         -> 8191.75 rounds to 8192  = 0x2000
  //   watchdog 0.1 s        ->   100  = 0x0064
  // 25 bytes with the query, padded with 7 NOPs to 32.
  const hycol_moteus_position_command c{-0.25f, 0.5f, 0.3f, 0.5f, 0.25f, 0.1f};
  const hycol_moteus_position_format fmt{HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16,
                                         HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16};
  hycol_can_frame f{};
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, true, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000a" "040520" "3cf6" "d007" "1e00" "0040" "0020" "0527" "6400"
                                 "140400130d" "50505050505050"));
  EXPECT_EQ(f.len, 32u);
}

TEST(CanMoteus, MixedResolutionsSplitSubframes) {
  // position float (0d 20), velocity + torque int16 (06 21), kp + kd int8
  // (02 23): 0.5 * 127 = 63.5 -> 64 = 0x40, 1.0 -> 0x7f.
  const hycol_moteus_position_command c{1.5f, -0.25f, 2.0f, 0.5f, 1.0f, 0.0f};
  const hycol_moteus_position_format fmt{HYCOL_MOTEUS_F32, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16,
                                         HYCOL_MOTEUS_INT8, HYCOL_MOTEUS_INT8, HYCOL_MOTEUS_IGNORE};
  hycol_can_frame f{};
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, false, &f), HYCOL_CAN_OK);
  // 1.5f = 0x3fc00000; -0.25 * 4000 = -1000 = 0xfc18; 2 * 100 = 200 = 0x00c8.
  EXPECT_EQ(payload(f), from_hex("01000a" "0d200000c03f" "0621" "18fc" "c800" "0223407f" "50"));
  EXPECT_EQ(f.len, 20u);
}

TEST(CanMoteus, StopBrakeQuery) {
  hycol_can_frame f{};
  ASSERT_EQ(hycol_moteus_encode_stop(&kHostToServo1, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("010000"));
  EXPECT_EQ(f.id, 0x0001u);
  ASSERT_EQ(hycol_moteus_encode_stop(&kHostToServo1, true, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("010000140400130d"));
  EXPECT_EQ(f.id, 0x8001u);
  EXPECT_EQ(f.flags, kFdBrsExt);
  ASSERT_EQ(hycol_moteus_encode_brake(&kHostToServo1, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("01000f"));
  ASSERT_EQ(hycol_moteus_encode_query(&kHostToServo1, &f), HYCOL_CAN_OK);
  EXPECT_EQ(payload(f), from_hex("140400130d"));
  EXPECT_EQ(f.id, 0x8001u);
}

TEST(CanMoteus, ArbitrationIds) {
  std::uint32_t id = 0;
  std::uint8_t flags = 0;
  const hycol_moteus_address servo_to_host{1, 0, 0};
  ASSERT_EQ(hycol_moteus_arbitration_id(&servo_to_host, false, &id, &flags), HYCOL_CAN_OK);
  EXPECT_EQ(id, 0x100u);
  EXPECT_EQ(flags, HYCOL_CAN_FD | HYCOL_CAN_BRS);
  const hycol_moteus_address src16{0x10, 1, 0};
  ASSERT_EQ(hycol_moteus_arbitration_id(&src16, false, &id, &flags), HYCOL_CAN_OK);
  EXPECT_EQ(id, 0x1001u);  // over 11 bits: extended although <= 0x7fff
  EXPECT_EQ(flags, kFdBrsExt);
  const hycol_moteus_address prefixed{0, 5, 0x1FFF};
  ASSERT_EQ(hycol_moteus_arbitration_id(&prefixed, true, &id, &flags), HYCOL_CAN_OK);
  EXPECT_EQ(id, 0x1FFF8005u);
  const hycol_moteus_address bad[] = {{0x80, 1, 0}, {0, 0x80, 0}, {0, 1, 0x2000}};
  for (const auto& a : bad) EXPECT_EQ(hycol_moteus_arbitration_id(&a, false, &id, &flags), HYCOL_CAN_ERR_ARGUMENT);
  hycol_can_frame f = sentinel_frame();
  EXPECT_EQ(hycol_moteus_encode_stop(&bad[0], false, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_TRUE(untouched(f));
}

TEST(CanMoteus, EncoderRangesChecked) {
  const hycol_moteus_position_format fmt16{HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16,
                                           HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16};
  hycol_can_frame f = sentinel_frame();
  // int16 position carries +-3.2767 rev: 3.27675 would round to 32768.
  hycol_moteus_position_command c{3.2767f, 0, 0, 1, 1, 0};
  EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt16, false, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.data[6], 0xffu);
  EXPECT_EQ(f.data[7], 0x7fu);
  f = sentinel_frame();
  const hycol_moteus_position_command out_of_range[] = {
      {3.27675f, 0, 0, 1, 1, 0}, {-4.0f, 0, 0, 1, 1, 0},  {0, 9.0f, 0, 1, 1, 0},
      {0, 0, 400.0f, 1, 1, 0},   {0, 0, 0, 1.5f, 1, 0},   {0, 0, 0, -0.1f, 1, 0},
      {0, 0, 0, 1, 1.01f, 0},    {0, 0, 0, 1, 1, -0.01f}, {0, 0, 0, 1, 1, 40.0f}};
  for (const auto& b : out_of_range) {
    EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, &b, &fmt16, false, &f), HYCOL_CAN_ERR_RANGE);
    EXPECT_TRUE(untouched(f));
  }
  // A wider resolution carries what int16 cannot.
  hycol_moteus_position_format fmt32 = fmt16;
  fmt32.position = HYCOL_MOTEUS_INT32;
  c.position = -4.0f;
  EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &fmt32, false, &f), HYCOL_CAN_OK);
  // Formats: position must be sent, resolutions must be known.
  f = sentinel_frame();
  hycol_moteus_position_format bad = fmt16;
  bad.position = HYCOL_MOTEUS_IGNORE;
  EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &bad, false, &f), HYCOL_CAN_ERR_ARGUMENT);
  bad = fmt16;
  bad.kd_scale = static_cast<hycol_moteus_res>(5);
  EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, &c, &bad, false, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(hycol_moteus_encode_position(&kHostToServo1, nullptr, &fmt16, false, &f), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_TRUE(untouched(f));
}

int32_t decode(const std::string& hex, hycol_moteus_reply* r) {
  const hycol_can_frame f = frame_of(from_hex(hex), 0x100);
  return hycol_moteus_decode_reply(&f, r);
}

TEST(CanMoteus, ReplyVariants) {
  hycol_moteus_reply r{};
  // NOP padding after the documented reply.
  ASSERT_EQ(decode("2404000a005000000170ff230d181400" "50505050", &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.present, 0x7Fu);
  // Non-minimal varuints: count 3 as 83 00, register 0x00d as 8d 00.
  ASSERT_EQ(decode("2083008d00181400", &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.present, HYCOL_MOTEUS_HAS_VOLTAGE | HYCOL_MOTEUS_HAS_TEMPERATURE | HYCOL_MOTEUS_HAS_FAULT);
  EXPECT_FLOAT_EQ(r.voltage, 12.0f);
  // Float position 0.5 (0x3f000000), int32 velocity -100000 * 0.00001 rev/s.
  ASSERT_EQ(decode("2d010000003f" "29026079feff", &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.present, HYCOL_MOTEUS_HAS_POSITION | HYCOL_MOTEUS_HAS_VELOCITY);
  EXPECT_FLOAT_EQ(r.position, 0.5f);
  EXPECT_FLOAT_EQ(r.velocity, -1.0f);
  // Registers the decoder does not report are skipped (0x010, int8).
  ASSERT_EQ(decode("211005" "2101f6", &r), HYCOL_CAN_OK);
  EXPECT_EQ(r.present, HYCOL_MOTEUS_HAS_POSITION);
  EXPECT_FLOAT_EQ(r.position, -0.1f);  // -10 * 0.01 rev
  // The NaN integer reads as NaN for a float register.
  ASSERT_EQ(decode("25010080", &r), HYCOL_CAN_OK);
  EXPECT_TRUE(std::isnan(r.position));
  EXPECT_EQ(r.present, HYCOL_MOTEUS_HAS_POSITION);
}

TEST(CanMoteus, ReplyRejected) {
  const struct {
    const char* hex;
    int32_t rc;
  } cases[] = {
      {"2404000a00500000", HYCOL_CAN_ERR_TRUNCATED},          // 4 int16 need 8 bytes, 5 left
      {"2404000a005000000170ff23", HYCOL_CAN_ERR_TRUNCATED},  // cut before the register
      {"24", HYCOL_CAN_ERR_TRUNCATED},                         // cut before the count
      {"2480", HYCOL_CAN_ERR_TRUNCATED},                       // varuint runs off the end
      {"24ffffffffff0100", HYCOL_CAN_ERR_MALFORMED},           // varuint longer than 5 bytes
      {"24ffffffff7f00", HYCOL_CAN_ERR_MALFORMED},             // fifth byte above 0x0f
      {"240000", HYCOL_CAN_ERR_MALFORMED},                     // zero count
      {"22ffffffff0f0000", HYCOL_CAN_ERR_MALFORMED},           // register numbers would wrap
      {"010000", HYCOL_CAN_ERR_MALFORMED},                     // a write subframe
      {"140400", HYCOL_CAN_ERR_MALFORMED},                     // a read subframe
      {"41010000", HYCOL_CAN_ERR_MALFORMED},                   // tunnelled stream
      {"302005", HYCOL_CAN_ERR_REMOTE},                        // write error
      {"310f01", HYCOL_CAN_ERR_REMOTE},                        // read error
      {"210080", HYCOL_CAN_ERR_MALFORMED},                     // mode: NaN has no integer meaning
      {"2d000000c07f", HYCOL_CAN_ERR_MALFORMED},               // mode as float NaN
      {"", HYCOL_CAN_ERR_LENGTH},                              // empty
      {"2404000a005000000170ff230d18140050", HYCOL_CAN_ERR_LENGTH},  // 17: no FD length
  };
  for (const auto& c : cases) {
    hycol_moteus_reply r{};
    r.mode = 99;
    const hycol_moteus_reply before = r;
    EXPECT_EQ(decode(c.hex, &r), c.rc) << c.hex;
    EXPECT_EQ(std::memcmp(&r, &before, sizeof r), 0) << c.hex;
  }
  hycol_moteus_reply r{};
  EXPECT_EQ(hycol_moteus_decode_reply(nullptr, &r), HYCOL_CAN_ERR_ARGUMENT);
  hycol_can_frame big{};
  big.len = 65;
  EXPECT_EQ(hycol_moteus_decode_reply(&big, &r), HYCOL_CAN_ERR_LENGTH);
}

TEST(CanMoteus, EveryPrefixOfTheDocumentedReplyIsHandled) {
  // Bounded and total: each cut either decodes (at a subframe boundary) or
  // reports a named error, never reads past len.
  const Bytes full = from_hex("2404000a005000000170ff230d181400");
  for (std::size_t len = 1; len <= full.size(); ++len) {
    if (!hycol_can_fd_len_ok(static_cast<std::uint32_t>(len))) continue;
    const hycol_can_frame f = frame_of(Bytes(full.begin(), full.begin() + static_cast<long>(len)), 0x100);
    hycol_moteus_reply r{};
    const int32_t rc = hycol_moteus_decode_reply(&f, &r);
    if (len == full.size()) {
      EXPECT_EQ(rc, HYCOL_CAN_OK) << len;
    } else {
      EXPECT_EQ(rc, HYCOL_CAN_ERR_TRUNCATED) << len;
    }
  }
}

// An independent statement of the moteus value encoding (the protocol's
// resolution table; round half away from zero; refused outside ±max or
// non-finite but for a NaN position): the error a command should give and
// the bits each value should have.
constexpr double kPerUnit[6][3] = {{100.0, 10000.0, 100000.0},    {10.0, 4000.0, 100000.0},
                                   {2.0, 100.0, 1000.0},          {127.0, 32767.0, 2147483647.0},
                                   {127.0, 32767.0, 2147483647.0}, {100.0, 1000.0, 1000000.0}};
constexpr double kMaxCount[3] = {127.0, 32767.0, 2147483647.0};

hycol_moteus_res res_of(const hycol_moteus_position_format& f, int i) {
  const hycol_moteus_res r[6] = {f.position, f.velocity, f.feedforward_torque, f.kp_scale, f.kd_scale, f.watchdog_timeout};
  return r[i];
}

std::int32_t reference_rc(const hycol_moteus_position_format& f, const float* v) {
  for (int i = 3; i < 5; ++i)
    if (res_of(f, i) != HYCOL_MOTEUS_IGNORE && std::isfinite(v[i]) && !(v[i] >= 0.0f && v[i] <= 1.0f))
      return HYCOL_CAN_ERR_RANGE;
  if (res_of(f, 5) != HYCOL_MOTEUS_IGNORE && std::isfinite(v[5]) && v[5] < 0.0f) return HYCOL_CAN_ERR_RANGE;
  for (int i = 0; i < 6; ++i) {
    const hycol_moteus_res r = res_of(f, i);
    if (r == HYCOL_MOTEUS_IGNORE) continue;
    if (!std::isfinite(v[i]) && !(i == 0 && std::isnan(v[i]))) return HYCOL_CAN_ERR_NOT_FINITE;
    if (r == HYCOL_MOTEUS_F32 || std::isnan(v[i])) continue;
    const float scaled = v[i] * static_cast<float>(kPerUnit[i][r]);  // the product in float, as sent
    if (std::abs(std::round(static_cast<double>(scaled))) > kMaxCount[r]) return HYCOL_CAN_ERR_RANGE;
  }
  return HYCOL_CAN_OK;
}

std::uint32_t reference_bits(const hycol_moteus_position_format& f, int i, float x) {
  const hycol_moteus_res r = res_of(f, i);
  std::uint32_t bits = 0;
  if (r == HYCOL_MOTEUS_F32) {
    std::memcpy(&bits, &x, 4);
    return bits;
  }
  const std::uint32_t mask = r == HYCOL_MOTEUS_INT8 ? 0xFFu : r == HYCOL_MOTEUS_INT16 ? 0xFFFFu : 0xFFFFFFFFu;
  if (std::isnan(x)) return static_cast<std::uint32_t>(-static_cast<std::int64_t>(kMaxCount[r]) - 1) & mask;
  const double count = std::round(static_cast<double>(x * static_cast<float>(kPerUnit[i][r])));
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(count)) & mask;
}

// The gateway's path: a layout prepared once and refilled per command gives
// the bytes and errors of hycol_moteus_encode_position, after any refused
// command (the values of every register are rewritten each time).
TEST(CanMoteus, PreparedCommandIsTheEncodedOne) {
  const hycol_moteus_position_format formats[] = {
      format16(),
      {HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16,
       HYCOL_MOTEUS_INT16},
      {HYCOL_MOTEUS_F32, HYCOL_MOTEUS_F32, HYCOL_MOTEUS_F32, HYCOL_MOTEUS_F32, HYCOL_MOTEUS_F32, HYCOL_MOTEUS_F32},
      {HYCOL_MOTEUS_INT8, HYCOL_MOTEUS_IGNORE, HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT8, HYCOL_MOTEUS_INT16,
       HYCOL_MOTEUS_INT8},
  };
  const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 1e-5f, 3.2767f, 3.27675f, 327.67f, 21474.0f,
                            1e9f, -1e9f, kNan, kInf, -kInf, 1.5f, -0.25f};
  std::uint32_t seed = 12345u;
  auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return seed;
  };
  int compared = 0, refused = 0;
  for (const auto& fmt : formats) {
    for (bool query : {false, true}) {
      hycol_moteus_position_layout layout;
      ASSERT_EQ(hycol_moteus_prepare_position(&kHostToServo1, &fmt, query, &layout), HYCOL_CAN_OK);
      for (int k = 0; k < 400; ++k) {
        float v[6];
        for (float& x : v) {
          const std::uint32_t r = next();
          x = (r & 3u) == 0u ? specials[(r >> 8) % (sizeof specials / sizeof specials[0])]
                             : (static_cast<float>((r >> 8) & 0xFFFFu) / 65535.0f - 0.3f) * ((r & 4u) ? 2.0f : 0.02f);
        }
        const hycol_moteus_position_command c{v[0], v[1], v[2], v[3], v[4], v[5]};
        hycol_can_frame encoded = sentinel_frame();
        const int32_t expected = hycol_moteus_encode_position(&kHostToServo1, &c, &fmt, query, &encoded);
        ASSERT_EQ(hycol_moteus_fill_position(&layout, &c), expected) << k;
        ASSERT_EQ(reference_rc(fmt, v), expected) << k;
        if (expected == HYCOL_CAN_OK) {
          for (int i = 0; i < 6; ++i) {
            if (layout.width[i] == 0) continue;
            std::uint32_t raw = 0;
            for (int b = 0; b < layout.width[i]; ++b)
              raw |= static_cast<std::uint32_t>(layout.frame.data[layout.offset[i] + b]) << (8 * b);
            ASSERT_EQ(raw, reference_bits(fmt, i, v[i])) << k << " value " << i;
          }
        }
        if (expected == HYCOL_CAN_OK) {
          ASSERT_TRUE(same_frame(layout.frame, encoded)) << k;
          ++compared;
        } else {
          ++refused;
        }
      }
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(refused, 200);
  hycol_moteus_position_layout layout;
  const hycol_moteus_position_format no_position = {HYCOL_MOTEUS_IGNORE, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16,
                                                    HYCOL_MOTEUS_IGNORE, HYCOL_MOTEUS_IGNORE, HYCOL_MOTEUS_IGNORE};
  EXPECT_EQ(hycol_moteus_prepare_position(&kHostToServo1, &no_position, true, &layout), HYCOL_CAN_ERR_ARGUMENT);
  const hycol_moteus_address bad{0x80, 1, 0};
  const hycol_moteus_position_format fmt = format16();
  EXPECT_EQ(hycol_moteus_prepare_position(&bad, &fmt, true, &layout), HYCOL_CAN_ERR_ARGUMENT);
  EXPECT_EQ(hycol_moteus_fill_position(nullptr, nullptr), HYCOL_CAN_ERR_ARGUMENT);
}

// A kept watchdog: later fills leave its bytes and ignore the command's
// value (even one a fill would refuse); everything else is refilled.
TEST(CanMoteus, KeptWatchdogIsLeftAsFilled) {
  const hycol_moteus_position_format fmt = {HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT16,
                                            HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16};
  hycol_moteus_position_layout layout;
  ASSERT_EQ(hycol_moteus_prepare_position(&kHostToServo1, &fmt, true, &layout), HYCOL_CAN_OK);
  const hycol_moteus_position_command first{0.01f, 0.0f, 0.0f, 1.0f, 1.0f, 0.02f};
  ASSERT_EQ(hycol_moteus_fill_position(&layout, &first), HYCOL_CAN_OK);
  hycol_moteus_keep_watchdog(&layout);
  const hycol_moteus_position_command later{-0.2f, 0.5f, 0.1f, 0.3f, 0.2f, -1.0f};
  ASSERT_EQ(hycol_moteus_fill_position(&layout, &later), HYCOL_CAN_OK);
  hycol_moteus_position_command expected = later;
  expected.watchdog_timeout = first.watchdog_timeout;
  hycol_can_frame encoded = sentinel_frame();
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &expected, &fmt, true, &encoded), HYCOL_CAN_OK);
  EXPECT_TRUE(same_frame(layout.frame, encoded));
  // Not kept: the same negative watchdog is refused.
  ASSERT_EQ(hycol_moteus_prepare_position(&kHostToServo1, &fmt, true, &layout), HYCOL_CAN_OK);
  EXPECT_EQ(hycol_moteus_fill_position(&layout, &later), HYCOL_CAN_ERR_RANGE);
}

// The reply the gateway asks for is read at fixed offsets; the same values
// sent as other subframes go through the general walk. Both must agree on
// every value, NaN counts included.
TEST(CanMoteus, StandardReplyReadsAsTheSubframeWalk) {
  std::uint32_t seed = 777u;
  auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return seed >> 8;
  };
  int agreed = 0, malformed = 0;
  for (int k = 0; k < 2000; ++k) {
    std::uint16_t w[4];
    std::uint8_t b[3];
    for (auto& x : w) x = (next() & 7u) == 0u ? 0x8000u : static_cast<std::uint16_t>(next());
    for (auto& x : b) x = (next() & 7u) == 0u ? 0x80u : static_cast<std::uint8_t>(next());
    auto le = [](Bytes& out, std::uint16_t x) {
      out.push_back(static_cast<std::uint8_t>(x & 0xFFu));
      out.push_back(static_cast<std::uint8_t>(x >> 8));
    };
    Bytes standard = {0x24, 0x04, 0x00};
    for (auto x : w) le(standard, x);
    standard.insert(standard.end(), {0x23, 0x0d, b[0], b[1], b[2]});
    Bytes split = {0x25, 0x00};
    le(split, w[0]);
    split.insert(split.end(), {0x27, 0x01});
    for (int i = 1; i < 4; ++i) le(split, w[i]);
    split.insert(split.end(), {0x21, 0x0d, b[0], 0x22, 0x0e, b[1], b[2], 0x50, 0x50, 0x50, 0x50, 0x50});
    ASSERT_EQ(split.size(), 24u);
    hycol_moteus_reply a, c;
    std::memset(&a, 0x11, sizeof a);
    std::memset(&c, 0x11, sizeof c);
    const hycol_can_frame fa = frame_of(standard, 0x100), fc = frame_of(split, 0x100);
    const int32_t ra = hycol_moteus_decode_reply(&fa, &a), rc = hycol_moteus_decode_reply(&fc, &c);
    ASSERT_EQ(ra, rc) << k;
    ASSERT_EQ(std::memcmp(&a, &c, sizeof a), 0) << k;
    (ra == HYCOL_CAN_OK ? agreed : malformed) += 1;
  }
  EXPECT_GT(agreed, 1000);
  EXPECT_GT(malformed, 100);
  // NOP padding after the standard reply (lengths 20, 24) keeps the fixed
  // offsets; anything else after it is walked, and counts (a later fault
  // subframe overrides the first).
  const std::string standard = "2404000a005000000170ff230d181400";
  hycol_moteus_reply r16{}, r20{}, r24{}, tail{};
  ASSERT_EQ(decode(standard, &r16), HYCOL_CAN_OK);
  ASSERT_EQ(decode(standard + "50505050", &r20), HYCOL_CAN_OK);
  ASSERT_EQ(decode(standard + "5050505050505050", &r24), HYCOL_CAN_OK);
  EXPECT_EQ(std::memcmp(&r16, &r20, sizeof r16), 0);
  EXPECT_EQ(std::memcmp(&r16, &r24, sizeof r16), 0);
  ASSERT_EQ(decode(standard + "210f0550", &tail), HYCOL_CAN_OK);
  EXPECT_EQ(r16.fault, 0);
  EXPECT_EQ(tail.fault, 5);
  EXPECT_EQ(tail.position, r16.position);
}

// Every encoder writes every field, the reserved bytes included: a board that
// copies frames a word at a time never sends stack bytes.
TEST(CanFrame, EncodersClearTheReservedBytes) {
  auto filled = [] {
    hycol_can_frame f;
    std::memset(&f, 0xEE, sizeof f);
    return f;
  };
  hycol_can_frame f = filled();
  const hycol_mit_command c{0.1f, 0.2f, 1.0f, 0.1f, 0.3f};
  ASSERT_EQ(hycol_mit_encode_command(&hycol_mit_ranges_mini_cheetah, 1, &c, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.reserved[0] | f.reserved[1], 0);
  f = filled();
  ASSERT_EQ(hycol_mit_encode_special(1, HYCOL_MIT_EXIT_MOTOR_MODE, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.reserved[0] | f.reserved[1], 0);
  f = filled();
  hycol_mit_reply r{};
  r.motor_id = 1;
  ASSERT_EQ(hycol_mit_encode_reply(&hycol_mit_ranges_mini_cheetah, &r, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.reserved[0] | f.reserved[1], 0);
  f = filled();
  ASSERT_EQ(hycol_moteus_encode_stop(&kHostToServo1, true, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.reserved[0] | f.reserved[1], 0);
  f = filled();
  const hycol_moteus_position_format fmt = format16();
  const hycol_moteus_position_command mc{0.01f, 0.0f, 0.0f, 1.0f, 1.0f, 0.0f};
  ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &mc, &fmt, true, &f), HYCOL_CAN_OK);
  EXPECT_EQ(f.reserved[0] | f.reserved[1], 0);
  hycol_moteus_position_layout layout;
  std::memset(&layout, 0xEE, sizeof layout);
  ASSERT_EQ(hycol_moteus_prepare_position(&kHostToServo1, &fmt, true, &layout), HYCOL_CAN_OK);
  EXPECT_EQ(layout.frame.reserved[0] | layout.frame.reserved[1], 0);
}

// The servo's side of a command (simulated drives, #8): the documented
// command, and every command the gateway encodes decodes back to its values
// within one count.
TEST(CanMoteus, ServoDecodesTheDocumentedCommand) {
  hycol_can_frame f = frame_of(from_hex("01000a07206000200150ff140400130d"), 0x8001);
  f.flags = kFdBrsExt;
  hycol_moteus_command c;
  ASSERT_EQ(hycol_moteus_decode_command(&f, &c), HYCOL_CAN_OK);
  EXPECT_EQ(c.destination, 1);
  EXPECT_EQ(c.source, 0);
  EXPECT_TRUE(c.reply_requested);
  EXPECT_TRUE(c.query);
  EXPECT_EQ(c.mode, HYCOL_MOTEUS_MODE_POSITION);
  EXPECT_EQ(c.present, HYCOL_MOTEUS_CMD_HAS_MODE | HYCOL_MOTEUS_CMD_HAS_POSITION | HYCOL_MOTEUS_CMD_HAS_VELOCITY |
                           HYCOL_MOTEUS_CMD_HAS_FEEDFORWARD);
  EXPECT_FLOAT_EQ(c.position.position, 0.0096f);
  EXPECT_FLOAT_EQ(c.position.velocity, 0.072f);
  EXPECT_FLOAT_EQ(c.position.feedforward_torque, -1.76f);
  // A stop: mode 0, no values.
  ASSERT_EQ(hycol_moteus_encode_stop(&kHostToServo1, true, &f), HYCOL_CAN_OK);
  ASSERT_EQ(hycol_moteus_decode_command(&f, &c), HYCOL_CAN_OK);
  EXPECT_EQ(c.mode, HYCOL_MOTEUS_MODE_STOPPED);
  EXPECT_EQ(c.present, static_cast<std::uint32_t>(HYCOL_MOTEUS_CMD_HAS_MODE));
  // Refused: a reply subframe in a command, a truncated write; out untouched.
  for (const char* hex : {"2404000a00", "01000a0a2000"}) {
    hycol_can_frame bad = frame_of(from_hex(hex), 0x8001);
    hycol_moteus_command before;
    std::memset(&before, 0x3C, sizeof before);
    hycol_moteus_command after = before;
    EXPECT_NE(hycol_moteus_decode_command(&bad, &after), HYCOL_CAN_OK) << hex;
    EXPECT_EQ(std::memcmp(&before, &after, sizeof before), 0) << hex;
  }
}

TEST(CanMoteus, ServoDecodesWhatTheGatewayEncodes) {
  const hycol_moteus_position_format fmt = {HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT16,
                                            HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16};
  std::uint32_t seed = 4242u;
  auto uniform = [&seed](float lo, float hi) {
    seed = seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(seed >> 8) / 16777216.0f;
  };
  for (int k = 0; k < 300; ++k) {
    const hycol_moteus_position_command in{k % 7 == 0 ? kNan : uniform(-3, 3), uniform(-20, 20), uniform(-30, 30),
                                           uniform(0, 1), uniform(0, 1), uniform(0, 30)};
    hycol_can_frame f;
    ASSERT_EQ(hycol_moteus_encode_position(&kHostToServo1, &in, &fmt, true, &f), HYCOL_CAN_OK);
    hycol_moteus_command c;
    ASSERT_EQ(hycol_moteus_decode_command(&f, &c), HYCOL_CAN_OK);
    EXPECT_EQ(c.present, 0x7Fu);
    EXPECT_TRUE(c.query);
    if (std::isnan(in.position)) {
      EXPECT_TRUE(std::isnan(c.position.position));
    } else {
      EXPECT_NEAR(c.position.position, in.position, 0.5e-5f + 1e-6f);
    }
    EXPECT_NEAR(c.position.velocity, in.velocity, 0.5e-5f + 1e-5f);
    EXPECT_NEAR(c.position.feedforward_torque, in.feedforward_torque, 0.005f + 1e-5f);
    EXPECT_NEAR(c.position.kp_scale, in.kp_scale, 0.5f / 32767.0f + 1e-6f);
    EXPECT_NEAR(c.position.kd_scale, in.kd_scale, 0.5f / 32767.0f + 1e-6f);
    EXPECT_NEAR(c.position.watchdog_timeout, in.watchdog_timeout, 0.0005f + 1e-5f);
  }
}

}  // namespace
