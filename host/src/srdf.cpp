#include "hycol/srdf.hpp"

#include <tinyxml.h>

#include "hycol/error.hpp"

namespace hycol {

std::vector<DisabledCollision> read_srdf_disabled_collisions(const std::string& path) {
  TiXmlDocument doc(path.c_str());
  if (!doc.LoadFile()) {
    if (doc.ErrorId() == TiXmlBase::TIXML_ERROR_OPENING_FILE) throw InputError(path + ": cannot open SRDF file");
    throw InputError(path + ":" + std::to_string(doc.ErrorRow()) + ": malformed XML: " + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw InputError(path + ": malformed SRDF: no <robot> element");
  std::vector<DisabledCollision> out;
  for (const TiXmlElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* l1 = e->Attribute("link1");
    const char* l2 = e->Attribute("link2");
    if (l1 == nullptr || l2 == nullptr)
      throw InputError(path + ":" + std::to_string(e->Row()) + ": disable_collisions: link1 and link2 are required");
    const char* reason = e->Attribute("reason");
    out.push_back({l1, l2, reason ? reason : "", e->Row()});
  }
  return out;
}

}  // namespace hycol
