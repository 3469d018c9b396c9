#include "hycol/npy.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <cstdlib>
#include <sstream>

#include "hycol/atomic_file.hpp"
#include "hycol/error.hpp"

namespace hycol {

namespace {
constexpr char kMagic[] = "\x93NUMPY";
static_assert(sizeof(double) == 8, "float64");
bool little_endian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}
}  // namespace

std::string encode_npy(const NpyArray& array) {
  if (!little_endian()) throw RuntimeFailure("npy: big-endian hosts are not supported");
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(array.rows()) + ", " +
                       std::to_string(array.cols()) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out(kMagic, 6);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  out += header;
  const std::size_t bytes = static_cast<std::size_t>(array.size()) * sizeof(double);
  const std::size_t at = out.size();
  out.resize(at + bytes);
  if (bytes) std::memcpy(&out[at], array.data(), bytes);
  return out;
}

NpyArray decode_npy(const std::string& bytes, const std::string& what) {
  auto fail = [&](const std::string& why) { return InputError(what + ": not a hycol .npy array: " + why); };
  if (bytes.size() < 10 || bytes.compare(0, 6, kMagic, 6) != 0) throw fail("no NumPy magic");
  if (bytes[6] != '\x01') throw fail("format version " + std::to_string(static_cast<int>(bytes[6])) + " (expected 1)");
  const std::size_t length =
      static_cast<std::uint8_t>(bytes[8]) | (static_cast<std::size_t>(static_cast<std::uint8_t>(bytes[9])) << 8);
  if (bytes.size() < 10 + length) throw fail("truncated header");
  const std::string header = bytes.substr(10, length);
  if (header.find("'descr': '<f8'") == std::string::npos) throw fail("dtype is not '<f8'");
  if (header.find("'fortran_order': False") == std::string::npos) throw fail("not C order");
  // 'shape': (ROWS, COLS): two decimal integers.
  const std::size_t at = header.find("'shape': (");
  if (at == std::string::npos) throw fail("no shape");
  const char* p = header.c_str() + at + 10;
  char* end = nullptr;
  const long long r = std::strtoll(p, &end, 10);
  if (end == p || end[0] != ',' || end[1] != ' ') throw fail("shape is not 2-D");
  p = end + 2;
  const long long c = std::strtoll(p, &end, 10);
  if (end == p || end[0] != ')' || r < 0 || c < 0) throw fail("shape is not 2-D");
  const auto rows = static_cast<Eigen::Index>(r), cols = static_cast<Eigen::Index>(c);
  const std::size_t payload = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) * sizeof(double);
  if (bytes.size() != 10 + length + payload)
    throw fail("size " + std::to_string(bytes.size()) + " bytes does not match shape (" + std::to_string(rows) + ", " +
               std::to_string(cols) + ")");
  NpyArray array(rows, cols);
  if (payload) std::memcpy(array.data(), bytes.data() + 10 + length, payload);
  return array;
}

void write_npy(const std::string& path, const NpyArray& array) { write_file_atomically(path, encode_npy(array)); }

NpyArray read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return decode_npy(s.str(), path);
}

}  // namespace hycol
