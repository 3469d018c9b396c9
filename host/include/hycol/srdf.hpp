// The parts of an SRDF (MoveIt's semantic robot description) that hycol uses.
#pragma once

#include <string>
#include <vector>

namespace hycol {

struct DisabledCollision {
  std::string link1, link2, reason;
  int line = 0;
};

// <disable_collisions link1= link2= reason=/> entries, in file order. Throws
// InputError naming the file and line for malformed XML or a missing attribute.
std::vector<DisabledCollision> read_srdf_disabled_collisions(const std::string& path);

}  // namespace hycol
