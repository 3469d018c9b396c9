// The gateway's configuration as C sources (`hycol generate`, when the robot
// config has a `can:` section):
//   hycol_gateway_<name>.h   declares hycol_<name>_gateway
//   <name>_gateway.c         hycol_<name>_gateway (hycol_gw_config), with the
//                            model tables' content hash and its own CRC-32
// Contents only; same description, same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hycol {

struct SafetyModelDescription;

struct GatewaySources {
  std::vector<std::pair<std::string, std::string>> files;  // empty without a can: section
  std::uint32_t crc32 = 0;
};

GatewaySources gateway_c_sources(const SafetyModelDescription& d);

}  // namespace hycol
