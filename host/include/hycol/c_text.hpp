// Text for generated C sources (`hycol generate`).
#pragma once

#include <cstdint>
#include <string>

namespace hycol {

std::string upper(const std::string& s);
// Text that is safe inside a C block comment.
std::string comment_text(const std::string& s);
// A C string literal: printable ASCII as is, the rest (and ", \, ?) escaped.
std::string c_string(const std::string& s);
// "0x0000ABCDu"
std::string hex32(std::uint32_t v);

}  // namespace hycol
