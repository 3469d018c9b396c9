// The gateway's configuration as `hycol generate` writes it
// (hycol_<robot>_gateway, firmware/loop/include/hycol/loop/gateway_config.h):
// the robot config's `can:` section and its bus plan in the firmware's units.
#pragma once

#include <string>
#include <vector>

#include "hycol/can_config.hpp"
#include "hycol/loop/gateway_config.h"

namespace hycol {

// hycol_gw_config holds pointers to its strings; this keeps them, and bound()
// gives the struct pointing into them with its crc32 filled in.
struct GatewayTables {
  hycol_gw_config config{};  // names, content_hash and crc32 unset
  std::vector<std::string> bus_names;
  std::string content_hash;

  hycol_gw_config bound() const;
};

// motor.joint is the joint's index in `joint_names` (the model's q order);
// periods come from `plan`; moteus gains turn into N·m/rev. Throws
// InputError "FILE: can: ..." when the firmware would refuse the result
// (hycol_gw_config_check) — a gap between the host's checks and the
// firmware's, never an ordinary input error.
GatewayTables gateway_tables(const CanConfig& can, const CanPlan& plan, const std::vector<std::string>& joint_names,
                             const std::string& content_hash);

}  // namespace hycol
