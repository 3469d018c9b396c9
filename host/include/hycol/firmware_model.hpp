// The firmware's model library (firmware/include/hycol/model.h) running on
// tables built in memory from a SafetyModelDescription: the numbers and
// CRC-32 of the C tables `hycol generate` writes (c_tables.hpp builds both),
// so a host tool evaluates the generated model itself, float or fixed point,
// without compiling the generated files (hycol validate).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hycol/c_tables.hpp"
#include "hycol/model.h"

namespace hycol {

struct SafetyModelDescription;

enum class FirmwarePath { Float, Fixed };

class FirmwareModel {
 public:
  // Throws InputError as fixed_tables() does, RuntimeFailure when the
  // firmware's own check refuses the tables.
  FirmwareModel(const SafetyModelDescription& d, FirmwarePath path);
  ~FirmwareModel();
  FirmwareModel(const FirmwareModel&) = delete;
  FirmwareModel& operator=(const FirmwareModel&) = delete;

  FirmwarePath path() const { return path_; }
  std::uint32_t crc32() const { return crc32_; }  // of the path's tables (hycol_model_info.crc32_f32 / _q)
  std::size_t pair_count() const { return pair_names_.size(); }
  const std::vector<std::string>& pair_names() const { return pair_names_; }

  // Per-thread scratch (hycol_data_f32 / hycol_data_q).
  class Scratch {
   public:
    explicit Scratch(const FirmwareModel& model);
    ~Scratch();
    Scratch(Scratch&&) noexcept;

   private:
    friend class FirmwareModel;
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };

  // Every pair's distance at q (rad, joint_count values; v = 0): capsule
  // pairs (m) then joint-space pairs (rad), <= 0 where the model predicts a
  // collision; the fixed path's Q27 converted to double. Throws
  // RuntimeFailure naming the firmware's error code.
  void distances(const double* q, Scratch& scratch, double* out) const;

 private:
  struct Storage;
  FirmwarePath path_;
  std::uint32_t crc32_ = 0;
  std::vector<std::string> pair_names_;
  std::unique_ptr<Storage> storage_;
};

}  // namespace hycol
