// A SafetyModelDescription as C sources for the firmware (`hycol generate`):
//   hycol_model_<name>.h   declarations, counts, and the documentation of the
//                          generation (version, content hash, inputs, Q formats,
//                          gains and limits)
//   <name>_info.c          hycol_<name>_info (name, version, hash, CRC-32s)
//   <name>_f32.c           hycol_<name>_f32 (float tables)
//   <name>_q.c             hycol_<name>_q (fixed-point tables)
// and, when the robot config has a `can:` section, the gateway's
// configuration (gateway_c_writer.hpp).
// Contents only: the caller writes them (all or nothing). Same description,
// same bytes: no time stamps, no absolute paths.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hycol {

struct SafetyModelDescription;

struct GeneratedSources {
  std::vector<std::pair<std::string, std::string>> files;  // file name -> content
  std::uint32_t crc32_f32 = 0, crc32_q = 0;
  std::uint32_t crc32_gateway = 0;  // 0 without a can: section
};

// Throws InputError when a value does not fit its fixed-point table (see
// fixed_tables in c_tables.hpp).
GeneratedSources generate_c_sources(const SafetyModelDescription& d);

// A float as a C literal that reads back as the same float: the shortest of
// %.6g .. %.9g that round-trips, with a '.0' where needed and an 'f' suffix
// ("0.02f", "1.0f", "-0.0f", "1e+10f").
std::string c_float_literal(float v);

}  // namespace hycol
