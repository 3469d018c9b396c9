// Truncated Fourier series baseline for the learned joint-space distance:
// d_S sampled on a full-turn grid, transformed with FFTW, and only the K
// strongest frequencies kept. It is the "how far does a plain spectral fit
// get with K numbers" reference the MLP is compared against.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "hycol/distance_model.hpp"
#include "hycol/distance_set.hpp"

namespace hycol {

constexpr int kFourierMaxJoints = 4;

// One real term a cos(ω·θ) + b sin(ω·θ) with θ_i = 2π (q_i − lower_i) / period_i.
// A frequency k and its conjugate −k are one term; the stored k is the one whose
// first non-zero entry (joint 0 first) is positive, so the DC term is k = 0, b = 0.
struct FourierTerm {
  std::array<int, kFourierMaxJoints> frequency{};  // entries at and past dimension() are 0
  double cos_amplitude = 0;
  double sin_amplitude = 0;
  double amplitude() const;  // hypot(cos_amplitude, sin_amplitude)
};

class FourierModel final : public DistanceModel {
 public:
  // Throws InputError when lower and period differ in size, the dimension is
  // not 1..4, a period is not positive and finite, or a term has a frequency
  // entry past the dimension or a non-finite amplitude.
  FourierModel(Eigen::VectorXd lower, Eigen::VectorXd period, std::vector<FourierTerm> terms);

  int dimension() const override { return static_cast<int>(lower_.size()); }
  double evaluate(const double* q, double* gradient) const override;
  // Global: Σ amplitude · |ω|₂ over the kept terms (center and half_width do
  // not tighten it), since each term's gradient has norm at most amplitude · |ω|₂.
  double lipschitz_bound(const double* center, double half_width) const override;

  std::string kind() const override { return "fourier"; }
  std::string spec() const override { return "fourier:" + std::to_string(terms_.size()); }
  std::size_t size() const override { return terms_.size(); }
  std::string size_unit() const override { return "coefficients"; }

  // Strongest first (the order fit_fourier ranked them in).
  const std::vector<FourierTerm>& terms() const { return terms_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& period() const { return period_; }

 private:
  Eigen::VectorXd lower_, period_;
  std::vector<FourierTerm> terms_;
  double lipschitz_ = 0;
};

// Fits d_S on `grid` (n = 1..4 joints, every range a full turn) with an n-D
// real FFT and keeps the `keep` terms of largest amplitude; ties go to the
// lexicographically smaller frequency vector. With every term kept the model
// interpolates the grid exactly. An even resolution's Nyquist frequency N/2 is
// split evenly between +N/2 and −N/2 (the real, symmetric interpolant), so a
// DFT coefficient with Nyquist indices along r joints is shared by 2^r
// frequencies of equal amplitude, ranked as separate terms.
// When keep exceeds the number of distinct terms, all of them are kept.
//
// Throws InputError when keep is 0, the grid is empty or inconsistent
// (sizes of lower/upper/resolution, values.size() != product of resolution, a
// non-finite value) or a range is not 2π within 1e-9; RuntimeFailure when FFTW
// cannot plan. Deterministic: FFTW_ESTIMATE plans on FFTW-aligned buffers.
FourierModel fit_fourier(const DistanceGrid& grid, std::size_t keep);

}  // namespace hycol
