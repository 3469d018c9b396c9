#include "hycol/c_tables.hpp"

#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "hycol/error.hpp"
#include "hycol/model.h"
#include "hycol/safety_model.hpp"

namespace hycol {
namespace {

constexpr int kMaxFrac = 30;
constexpr double kMaxRelativeError = 1e-6;
// model.h's working formats.
constexpr int kUnitFrac = 30;     // HYCOL_Q_UNIT_FRAC: rotations, axes
constexpr int kLengthFrac = 27;   // HYCOL_Q_LENGTH_FRAC: origins and capsules must fit it
constexpr int kDistanceFrac = 27; // HYCOL_Q_DISTANCE_FRAC: offsets and d0 are compared with distances
constexpr int kTorqueFrac = 20;   // HYCOL_Q_TORQUE_FRAC: torque limits saturate torques

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// A table to quantise: its values and, per value, where it comes from.
struct Table {
  std::string name, unit;
  std::vector<double> values;
  std::vector<std::string> where;  // "file: field" per value
  // Rounding errors up to this are accepted whatever the table's range: a
  // network's parameters only need to be as exact as its Q27 output
  // resolution allows (a lone small output bias would otherwise fail).
  double absolute_tolerance = 0;
  void add(double v, const std::string& w) {
    values.push_back(v);
    where.push_back(w);
  }
};

[[noreturn]] void fail(const std::string& where, double value, const std::string& why) {
  throw InputError(where + " = " + number(value) + ": " + why + " (fixed point, checked at generation time)");
}

// Chooses the table's format (or checks the fixed one), returns the integers.
std::vector<std::int32_t> quantise(const Table& t, std::vector<FixedFormat>* formats, int& frac_out,
                                   int fixed = -1, int working_frac = -1, const char* working = nullptr) {
  double max_abs = 0;
  std::size_t largest = 0;
  for (std::size_t i = 0; i < t.values.size(); ++i)
    if (std::abs(t.values[i]) > max_abs) {
      max_abs = std::abs(t.values[i]);
      largest = i;
    }
  int frac = fixed >= 0 ? fixed : fixed_frac(max_abs);
  if (t.values.empty()) frac = fixed >= 0 ? fixed : kMaxFrac;
  if (!t.values.empty()) {
    if (frac < 0 || (fixed >= 0 && fixed_frac(max_abs) < fixed))
      fail(t.where[largest], t.values[largest],
           fixed >= 0 ? "does not fit Q" + std::to_string(fixed) : "does not fit 32-bit fixed point even at Q0");
    if (working_frac >= 0 && fixed_frac(max_abs) < working_frac)
      fail(t.where[largest], t.values[largest], std::string("beyond the firmware's ") + working);
  }
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < t.values.size(); ++i) {
    const std::int32_t q = to_fixed(t.values[i], frac);
    const double error = std::abs(std::ldexp(static_cast<double>(q), -frac) - t.values[i]);
    if (error > kMaxRelativeError * max_abs && error > t.absolute_tolerance) {
      char why[160];
      std::snprintf(why, sizeof why, "Q%d rounds it with an error of %.3g, more than 1e-6 of its table's largest |value| %.9g",
                    frac, error, max_abs);
      fail(t.where[i], t.values[i], why);
    }
    out.push_back(q);
  }
  if (formats) formats->push_back({t.name, t.unit, frac, max_abs, t.values.size()});
  frac_out = frac;
  return out;
}

class Writer {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xFFu));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) u8(static_cast<std::uint8_t>((v >> (8 * k)) & 0xFFu));
  }
  void number(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u32(bits);
  }
  void number(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  template <class C>
  void numbers(const C& values) {
    for (const auto& v : values) number(v);
  }
  void string(const std::string& s) {
    bytes_ += s;
    u8(0);
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

template <class Number>
std::string serialise(const ModelTables<Number>& t, bool fixed) {
  Writer w;
  w.u8(static_cast<std::uint8_t>(t.joint_names.size()));
  w.u8(static_cast<std::uint8_t>(t.frames.size()));
  w.u8(static_cast<std::uint8_t>(t.capsules.size()));
  w.u8(static_cast<std::uint8_t>(t.capsule_pairs.size()));
  w.u8(static_cast<std::uint8_t>(t.networks.size()));
  w.u8(static_cast<std::uint8_t>(t.joint_space_pairs.size()));
  if (fixed) {
    w.u8(t.origin_frac);
    w.u8(t.capsule_frac);
    w.u8(t.offset_frac);
    w.u8(t.torque_limit_frac);
  }
  for (const auto& f : t.frames) {
    w.u8(f.parent);
    w.u8(f.joint);
    w.numbers(f.origin);
    w.numbers(f.a);
    w.numbers(f.b);
    w.numbers(f.c);
    w.numbers(f.axis);
  }
  for (const auto& c : t.capsules) {
    w.u8(c.frame);
    w.numbers(c.a);
    w.numbers(c.b);
    w.number(c.radius);
  }
  for (const auto& p : t.capsule_pairs) {
    w.u8(p[0]);
    w.u8(p[1]);
  }
  for (const auto& n : t.networks) {
    w.u8(static_cast<std::uint8_t>(n.sizes.size()));
    for (std::uint16_t s : n.sizes) w.u16(s);
    if (fixed) {
      for (std::uint8_t f : n.weight_frac) w.u8(f);
      for (std::uint8_t f : n.bias_frac) w.u8(f);
    }
    w.numbers(n.parameters);
  }
  for (const auto& p : t.joint_space_pairs) {
    w.u8(p.network);
    w.u8(static_cast<std::uint8_t>(p.joints.size()));
    for (std::uint8_t j : p.joints) w.u8(j);
    for (std::int8_t s : p.signs) w.u8(static_cast<std::uint8_t>(s));
    w.number(p.offset);
  }
  for (const auto* g : {&t.capsule_gains, &t.joint_space_gains}) {
    w.number(g->d0);
    w.number(g->ke);
    w.number(g->kv);
    if (fixed) {
      w.u8(g->d0_frac);
      w.u8(g->ke_frac);
      w.u8(g->kv_frac);
    }
  }
  w.numbers(t.torque_limit);
  for (const auto& s : t.joint_names) w.string(s);
  for (const auto& s : t.pair_names) w.string(s);
  return w.take();
}

std::uint8_t u8(int v) { return static_cast<std::uint8_t>(v); }
std::uint8_t frame_index(int f) { return f < 0 ? std::uint8_t{255} : u8(f); }

// Everything but the numbers: same in both tables.
template <class Number>
ModelTables<Number> skeleton(const SafetyModelDescription& d) {
  ModelTables<Number> t;
  t.joint_names = d.joint_names;
  t.pair_names = d.pair_names();
  for (const SafetyFrame& f : d.frames) {
    typename ModelTables<Number>::Frame o;
    o.parent = frame_index(f.parent);
    o.joint = u8(f.q);
    t.frames.push_back(o);
  }
  for (const SafetyCapsule& c : d.capsules) {
    typename ModelTables<Number>::Capsule o;
    o.frame = frame_index(c.frame);
    t.capsules.push_back(o);
  }
  for (const SafetyCapsulePair& p : d.capsule_pairs) t.capsule_pairs.push_back({u8(p.capsule_a), u8(p.capsule_b)});
  for (const SafetyNetwork& n : d.networks) {
    typename ModelTables<Number>::Network o;
    for (int s : n.layers) o.sizes.push_back(static_cast<std::uint16_t>(s));
    o.weight_frac.assign(n.layers.size() - 1, 0);
    o.bias_frac.assign(n.layers.size() - 1, 0);
    t.networks.push_back(o);
  }
  for (const SafetyJointSpacePair& p : d.joint_space_pairs) {
    typename ModelTables<Number>::JointSpacePair o;
    o.network = u8(p.network);
    for (int q : p.joints) o.joints.push_back(u8(q));
    for (int s : p.signs) o.signs.push_back(static_cast<std::int8_t>(s));
    t.joint_space_pairs.push_back(o);
  }
  return t;
}

template <int N>
void put(std::array<float, N>& out, const double* v) {
  for (int i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(v[i]);
}

// Row-major copy of a 3x3 matrix.
std::array<double, 9> rows(const Eigen::Matrix3d& m) {
  std::array<double, 9> r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[static_cast<std::size_t>(3 * i + j)] = m(i, j);
  return r;
}

}  // namespace

int fixed_frac(double max_abs) {
  if (!std::isfinite(max_abs)) return -1;
  for (int frac = kMaxFrac; frac >= 0; --frac)
    if (std::round(std::ldexp(std::abs(max_abs), frac)) <= 2147483647.0) return frac;
  return -1;
}

std::int32_t to_fixed(double value, int frac) {
  const double scaled = std::round(std::ldexp(value, frac));
  if (!(std::abs(scaled) <= 2147483647.0)) throw InputError("to_fixed: " + number(value) + " does not fit Q" + std::to_string(frac));
  return static_cast<std::int32_t>(scaled);
}

FloatTables float_tables(const SafetyModelDescription& d) {
  FloatTables t = skeleton<float>(d);
  for (std::size_t i = 0; i < d.frames.size(); ++i) {
    const SafetyFrame& f = d.frames[i];
    FloatTables::Frame& o = t.frames[i];
    put<3>(o.origin, f.origin.data());
    put<9>(o.a, rows(f.a).data());
    put<9>(o.b, rows(f.b).data());
    put<9>(o.c, rows(f.c).data());
    put<3>(o.axis, f.axis.data());
  }
  for (std::size_t i = 0; i < d.capsules.size(); ++i) {
    put<3>(t.capsules[i].a, d.capsules[i].capsule.a.data());
    put<3>(t.capsules[i].b, d.capsules[i].capsule.b.data());
    t.capsules[i].radius = static_cast<float>(d.capsules[i].capsule.radius);
  }
  for (std::size_t i = 0; i < d.networks.size(); ++i)
    for (Eigen::Index k = 0; k < d.networks[i].parameters.size(); ++k)
      t.networks[i].parameters.push_back(static_cast<float>(d.networks[i].parameters[k]));
  for (std::size_t i = 0; i < d.joint_space_pairs.size(); ++i)
    t.joint_space_pairs[i].offset = static_cast<float>(d.joint_space_pairs[i].offset);
  auto gains = [](const RobotConfig::SafetyGains& g) {
    return FloatTables::Gains{static_cast<float>(g.d0), static_cast<float>(g.ke), static_cast<float>(g.kv), 0, 0, 0};
  };
  t.capsule_gains = gains(d.capsule_gains);
  t.joint_space_gains = gains(d.joint_space_gains);
  for (double v : d.torque_limit) t.torque_limit.push_back(static_cast<float>(v));
  return t;
}

FixedTables fixed_tables(const SafetyModelDescription& d, std::vector<FixedFormat>* formats) {
  FixedTables t = skeleton<std::int32_t>(d);
  int frac = 0;
  const std::string frame_where = d.urdf_path + ": joint ";

  Table origins{"frames[].origin", "m", {}, {}, 0.0};
  for (const SafetyFrame& f : d.frames)
    for (int k = 0; k < 3; ++k) origins.add(f.origin[k], frame_where + f.joint + " origin (in " + (f.parent < 0 ? std::string("the root body") : d.frames[static_cast<std::size_t>(f.parent)].link) + ")");
  const auto origin_q = quantise(origins, formats, frac, -1, kLengthFrac, "Q27 m working format (|v| < 16 m)");
  t.origin_frac = u8(frac);

  Table unit{"frames[].a, b, c, axis", "1", {}, {}, 0.0};
  for (const SafetyFrame& f : d.frames) {
    for (const auto* m : {&f.a, &f.b, &f.c})
      for (double v : rows(*m)) unit.add(v, frame_where + f.joint + " rotation");
    for (int k = 0; k < 3; ++k) unit.add(f.axis[k], frame_where + f.joint + " axis");
  }
  const auto unit_q = quantise(unit, formats, frac, kUnitFrac);
  for (std::size_t i = 0, o = 0, u = 0; i < d.frames.size(); ++i) {
    FixedTables::Frame& f = t.frames[i];
    for (auto& v : f.origin) v = origin_q[o++];
    for (auto* m : {&f.a, &f.b, &f.c})
      for (auto& v : *m) v = unit_q[u++];
    for (auto& v : f.axis) v = unit_q[u++];
  }

  Table capsules{"capsules[].a, b, radius", "m", {}, {}, 0.0};
  for (const SafetyCapsule& c : d.capsules) {
    const std::string w = d.pairs_path + ": capsules.links." + c.body;
    for (int k = 0; k < 3; ++k) capsules.add(c.capsule.a[k], w + ".a");
    for (int k = 0; k < 3; ++k) capsules.add(c.capsule.b[k], w + ".b");
    capsules.add(c.capsule.radius, w + ".radius");
  }
  const auto capsule_q = quantise(capsules, formats, frac, -1, kLengthFrac, "Q27 m working format (|v| < 16 m)");
  t.capsule_frac = u8(frac);
  for (std::size_t i = 0, k = 0; i < d.capsules.size(); ++i) {
    for (auto& v : t.capsules[i].a) v = capsule_q[k++];
    for (auto& v : t.capsules[i].b) v = capsule_q[k++];
    t.capsules[i].radius = capsule_q[k++];
  }

  for (std::size_t i = 0; i < d.networks.size(); ++i) {
    const SafetyNetwork& n = d.networks[i];
    std::size_t offset = 0;
    for (std::size_t l = 0; l + 1 < n.layers.size(); ++l) {
      const auto in = static_cast<std::size_t>(n.layers[l]), out = static_cast<std::size_t>(n.layers[l + 1]);
      for (int part = 0; part < 2; ++part) {
        const std::size_t count = part == 0 ? in * out : out;
        const std::string what = "layer " + std::to_string(l) + (part == 0 ? " weights" : " biases");
        Table table{"networks[" + std::to_string(i) + "] (" + n.pair + ") " + what, "", {}, {}, 0.0};
        table.absolute_tolerance = std::ldexp(1.0, -(HYCOL_Q_DISTANCE_FRAC + 2));  // a quarter of Q27's step
        for (std::size_t k = 0; k < count; ++k)
          table.add(n.parameters[static_cast<Eigen::Index>(offset + k)],
                    n.file + ": model_data.parameters[" + std::to_string(offset + k) + "] (" + what + ")");
        const auto q = quantise(table, formats, frac);
        (part == 0 ? t.networks[i].weight_frac : t.networks[i].bias_frac)[l] = u8(frac);
        t.networks[i].parameters.insert(t.networks[i].parameters.end(), q.begin(), q.end());
        offset += count;
      }
    }
  }

  Table offsets{"joint_space_pairs[].offset (" + d.offset_kind + ")", "rad", {}, {}, 0.0};
  for (const SafetyJointSpacePair& p : d.joint_space_pairs)
    offsets.add(p.offset, d.networks[static_cast<std::size_t>(p.network)].file + ": offset_" + p.offset_kind);
  const auto offset_q = quantise(offsets, formats, frac, -1, kDistanceFrac, "Q27 distances (|v| < 16)");
  t.offset_frac = u8(frac);
  for (std::size_t i = 0; i < d.joint_space_pairs.size(); ++i) t.joint_space_pairs[i].offset = offset_q[i];

  auto gains = [&](const RobotConfig::SafetyGains& g, const std::string& key, const char* length) {
    FixedTables::Gains o;
    const std::string w = d.config_path + ": " + key;
    const struct {
      const char* name;
      double value;
      std::int32_t* out;
      std::uint8_t* frac;
      std::string unit;
    } parts[3] = {{"d0", g.d0, &o.d0, &o.d0_frac, length},
                  {"ke", g.ke, &o.ke, &o.ke_frac, std::string(key == "safety.capsule" ? "N/m" : "N m/rad")},
                  {"kv", g.kv, &o.kv, &o.kv_frac, std::string(key == "safety.capsule" ? "N s/m" : "N m s/rad")}};
    for (const auto& p : parts) {
      Table table{key + "." + p.name, p.unit, {}, {}, 0.0};
      table.add(p.value, w + "." + p.name);
      const bool is_d0 = std::string(p.name) == "d0";
      *p.out = quantise(table, formats, frac, -1, is_d0 ? kDistanceFrac : -1, "Q27 distances (|v| < 16)")[0];
      *p.frac = u8(frac);
    }
    return o;
  };
  t.capsule_gains = gains(d.capsule_gains, "safety.capsule", "m");
  t.joint_space_gains = gains(d.joint_space_gains, "safety.joint_space", "rad");

  Table torque{"torque_limit[]", "N m", {}, {}, 0.0};
  for (std::size_t j = 0; j < d.torque_limit.size(); ++j)
    torque.add(d.torque_limit[j], (d.torque_limit_source[j] == "URDF effort limit" ? d.urdf_path + ": joint " + d.joint_names[j] + " effort"
                                                                                   : d.config_path + ": " + d.torque_limit_source[j]));
  t.torque_limit = quantise(torque, formats, frac, -1, kTorqueFrac, "Q20 N m torques (|v| < 2048 N m)");
  t.torque_limit_frac = u8(frac);
  return t;
}

std::string canonical_bytes(const FloatTables& t) { return serialise(t, false); }
std::string canonical_bytes(const FixedTables& t) { return serialise(t, true); }

std::uint32_t crc32(const std::string& bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  crc = ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()));
  return static_cast<std::uint32_t>(crc);
}

}  // namespace hycol
