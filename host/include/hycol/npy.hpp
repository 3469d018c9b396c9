// NumPy .npy files (format 1.0): 2-D, float64, little-endian, C order. The
// dataset's arrays are read back by hycol and by `numpy.load` alike.
#pragma once

#include <Eigen/Core>
#include <string>

namespace hycol {

// rows x cols as stored (row k is one record).
using NpyArray = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string encode_npy(const NpyArray& array);
// Throws InputError naming `what` (the file) when the bytes are not a 2-D
// little-endian float64 C-order array.
NpyArray decode_npy(const std::string& bytes, const std::string& what);

void write_npy(const std::string& path, const NpyArray& array);  // atomically
NpyArray read_npy(const std::string& path);

}  // namespace hycol
