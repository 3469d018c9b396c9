// The firmware's model tables (firmware/include/hycol/model.h) as host values:
// float and fixed point, their canonical serialisation and CRC-32, and the
// fixed-point format rule. `hycol generate` prints these tables as C; the
// host reference of the firmware evaluates the same numbers.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hycol {

struct SafetyModelDescription;

// Tables of one model, as in model.h: Number is float (hycol_model_f32) or
// int32_t (hycol_model_q). The *_frac fields are used by the fixed-point
// tables only (0 in the float ones); frame/capsule parents use 255 for the
// root (HYCOL_ROOT_FRAME).
template <class Number>
struct ModelTables {
  struct Frame {
    std::uint8_t parent = 255, joint = 0;
    std::array<Number, 3> origin{};
    std::array<Number, 9> a{}, b{}, c{};
    std::array<Number, 3> axis{};
  };
  struct Capsule {
    std::uint8_t frame = 255;
    std::array<Number, 3> a{}, b{};
    Number radius{};
  };
  struct Network {
    std::vector<std::uint16_t> sizes;
    std::vector<std::uint8_t> weight_frac, bias_frac;  // per weight layer
    std::vector<Number> parameters;
  };
  struct JointSpacePair {
    std::uint8_t network = 0;
    std::vector<std::uint8_t> joints;
    std::vector<std::int8_t> signs;
    Number offset{};
  };
  struct Gains {
    Number d0{}, ke{}, kv{};
    std::uint8_t d0_frac = 0, ke_frac = 0, kv_frac = 0;
  };

  std::vector<std::string> joint_names, pair_names;
  std::uint8_t origin_frac = 0, capsule_frac = 0, offset_frac = 0, torque_limit_frac = 0;
  std::vector<Frame> frames;
  std::vector<Capsule> capsules;
  std::vector<std::array<std::uint8_t, 2>> capsule_pairs;
  std::vector<Network> networks;
  std::vector<JointSpacePair> joint_space_pairs;
  Gains capsule_gains, joint_space_gains;
  std::vector<Number> torque_limit;
};

using FloatTables = ModelTables<float>;
using FixedTables = ModelTables<std::int32_t>;

// One fixed-point table's format, for the generated header's documentation.
struct FixedFormat {
  std::string table;     // "frames[].origin", "networks[0] layer 1 weights", "safety.capsule.d0", ...
  std::string unit;
  int frac = 0;
  double max_abs = 0;    // largest |value| of the table
  std::size_t count = 0;
};

// The format rule: the largest frac <= 30 with round(max_abs * 2^frac) <=
// 2^31 - 1; -1 when not even frac 0 fits.
int fixed_frac(double max_abs);
// round(value * 2^frac), half away from zero.
std::int32_t to_fixed(double value, int frac);

// The tables of `d`: every double rounded to float.
FloatTables float_tables(const SafetyModelDescription& d);

// The tables of `d` in fixed point, one format per table (model.h: frames'
// origins, capsules, offsets, torque limits, each gain, each network layer's
// weights and biases; rotations and axes Q30). Throws InputError naming the
// table, value and file when a table does not fit even Q0, when a value's
// quantisation error exceeds 1e-6 of its table's largest |value| (a table
// whose values are all below ~5e-4 cannot be held even at Q30), when origins
// or capsules are beyond the Q27 m working format (16 m), offsets and d0
// beyond the Q27 distances (16) or torque limits beyond the Q20 N·m torques
// (2048 N·m).
FixedTables fixed_tables(const SafetyModelDescription& d, std::vector<FixedFormat>* formats = nullptr);

// model.h's canonical serialisation (little-endian, floats as IEEE bits).
std::string canonical_bytes(const FloatTables& t);
std::string canonical_bytes(const FixedTables& t);

// zlib crc32 (IEEE 802.3, reflected; crc32("123456789") = 0xCBF43926).
std::uint32_t crc32(const std::string& bytes);
inline std::uint32_t tables_crc32(const FloatTables& t) { return crc32(canonical_bytes(t)); }
inline std::uint32_t tables_crc32(const FixedTables& t) { return crc32(canonical_bytes(t)); }

// FNV-1a, 64 bits.
class Fnv1a64 {
 public:
  void update(const std::string& bytes) {
    for (unsigned char c : bytes) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ull;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace hycol
