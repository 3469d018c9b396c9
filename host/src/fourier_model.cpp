#include "hycol/det_math.hpp"
#include "hycol/fourier_model.hpp"

#include <fftw3.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <mutex>
#include <queue>
#include <utility>

#include "hycol/error.hpp"

namespace hycol {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kFullTurnTolerance = 1e-9;

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

[[noreturn]] void input_error(const std::string& what) { throw InputError("fourier: " + what); }

// FFTW's planner keeps global state: creating and destroying plans must be
// serialised across threads (fftw_execute itself is safe).
std::mutex& fftw_planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

struct FftwFree {
  void operator()(void* memory) const { fftw_free(memory); }
};

class R2cPlan {
 public:
  R2cPlan(const std::vector<int>& row_major_dims, double* in, fftw_complex* out) {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    // FFTW_ESTIMATE picks the algorithm from the sizes alone (no timing), so
    // the same grid always goes through the same arithmetic.
    plan_ = fftw_plan_dft_r2c(static_cast<int>(row_major_dims.size()), row_major_dims.data(), in, out,
                              FFTW_ESTIMATE);
  }
  ~R2cPlan() {
    if (plan_ == nullptr) return;
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(plan_);
  }
  R2cPlan(const R2cPlan&) = delete;
  R2cPlan& operator=(const R2cPlan&) = delete;

  bool valid() const { return plan_ != nullptr; }
  void execute() const { fftw_execute(plan_); }

 private:
  fftw_plan plan_ = nullptr;
};

// Returns the number of grid nodes.
std::size_t check_grid(const DistanceGrid& grid) {
  const Eigen::Index joints = grid.lower.size();
  if (joints < 1 || joints > kFourierMaxJoints)
    input_error("grid.lower has " + std::to_string(joints) + " joints, expected 1 to " +
                std::to_string(kFourierMaxJoints));
  if (grid.upper.size() != joints || grid.resolution.size() != joints)
    input_error("grid.lower, grid.upper and grid.resolution have " + std::to_string(joints) + ", " +
                std::to_string(grid.upper.size()) + " and " + std::to_string(grid.resolution.size()) +
                " entries, expected the same count");
  std::size_t nodes = 1;
  for (Eigen::Index i = 0; i < joints; ++i) {
    const std::string joint = "[" + std::to_string(i) + "]";
    if (grid.resolution[i] < 1)
      input_error("grid.resolution" + joint + " is " + std::to_string(grid.resolution[i]) +
                  ", expected at least 1 (the grid is empty)");
    // FFTW's basic interface counts elements in int.
    if (nodes > static_cast<std::size_t>(INT_MAX) / static_cast<std::size_t>(grid.resolution[i]))
      input_error("grid.resolution has more than " + std::to_string(INT_MAX) + " nodes");
    nodes *= static_cast<std::size_t>(grid.resolution[i]);
    const double range = grid.upper[i] - grid.lower[i];
    if (!std::isfinite(grid.lower[i]) || !(std::abs(range - kTwoPi) <= kFullTurnTolerance))
      input_error("grid.upper" + joint + " - grid.lower" + joint + " is " + number(range) +
                  ", expected a full turn 2*pi (the series is periodic)");
  }
  if (static_cast<std::size_t>(grid.values.size()) != nodes)
    input_error("grid.values has " + std::to_string(grid.values.size()) + " entries, expected " +
                std::to_string(nodes) + " (the product of grid.resolution)");
  for (Eigen::Index j = 0; j < grid.values.size(); ++j)
    if (!std::isfinite(grid.values[j]))
      input_error("grid.values[" + std::to_string(j) + "] is " + number(grid.values[j]) + ", expected finite");
  return nodes;
}

struct RankedTerm {
  FourierTerm term;
  double amplitude;
};

// The stronger term first; equal amplitudes in frequency order, so the kept
// set does not depend on the order terms were visited in.
bool ranks_before(const RankedTerm& a, const RankedTerm& b) {
  if (a.amplitude != b.amplitude) return a.amplitude > b.amplitude;
  return a.term.frequency < b.term.frequency;
}

// The representative of {k, -k}: the first non-zero entry is positive.
bool canonical(const std::array<int, kFourierMaxJoints>& frequency, int joints) {
  for (int i = 0; i < joints; ++i)
    if (frequency[i] != 0) return frequency[i] > 0;
  return true;  // DC
}

}  // namespace

double FourierTerm::amplitude() const { return std::hypot(cos_amplitude, sin_amplitude); }

FourierModel::FourierModel(Eigen::VectorXd lower, Eigen::VectorXd period, std::vector<FourierTerm> terms)
    : lower_(std::move(lower)), period_(std::move(period)), terms_(std::move(terms)) {
  const Eigen::Index joints = lower_.size();
  if (joints < 1 || joints > kFourierMaxJoints)
    input_error("lower has " + std::to_string(joints) + " joints, expected 1 to " +
                std::to_string(kFourierMaxJoints));
  if (period_.size() != joints)
    input_error("period has " + std::to_string(period_.size()) + " entries, expected " + std::to_string(joints) +
                " (as lower)");
  for (Eigen::Index i = 0; i < joints; ++i) {
    if (!std::isfinite(lower_[i])) input_error("lower[" + std::to_string(i) + "] is not finite");
    if (!(std::isfinite(period_[i]) && period_[i] > 0))
      input_error("period[" + std::to_string(i) + "] is " + number(period_[i]) + ", expected positive");
  }
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    const FourierTerm& term = terms_[t];
    for (int i = static_cast<int>(joints); i < kFourierMaxJoints; ++i)
      if (term.frequency[static_cast<std::size_t>(i)] != 0)
        input_error("term " + std::to_string(t) + " has frequency entry " + std::to_string(i) +
                    " past the dimension " + std::to_string(joints));
    if (!std::isfinite(term.cos_amplitude) || !std::isfinite(term.sin_amplitude))
      input_error("term " + std::to_string(t) + " has a non-finite amplitude");
    double omega_squared = 0;
    for (Eigen::Index i = 0; i < joints; ++i) {
      const double omega = term.frequency[static_cast<std::size_t>(i)] * kTwoPi / period_[i];
      omega_squared += omega * omega;
    }
    lipschitz_ += term.amplitude() * std::sqrt(omega_squared);
  }
}

double FourierModel::evaluate(const double* q, double* gradient) const {
  const int joints = dimension();
  std::array<double, kFourierMaxJoints> angle_per_unit{}, angle{}, slope_sum{};
  for (int i = 0; i < joints; ++i) {
    angle_per_unit[static_cast<std::size_t>(i)] = kTwoPi / period_[i];
    angle[static_cast<std::size_t>(i)] = (q[i] - lower_[i]) * angle_per_unit[static_cast<std::size_t>(i)];
  }
  double value = 0;
  for (const FourierTerm& term : terms_) {
    double phase = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(joints); ++i) phase += term.frequency[i] * angle[i];
    double cosine = 0, sine = 0;
    det::sincos(phase, &sine, &cosine);
    value += term.cos_amplitude * cosine + term.sin_amplitude * sine;
    if (gradient != nullptr) {
      const double slope = term.sin_amplitude * cosine - term.cos_amplitude * sine;
      for (std::size_t i = 0; i < static_cast<std::size_t>(joints); ++i) slope_sum[i] += slope * term.frequency[i];
    }
  }
  if (gradient != nullptr)
    for (int i = 0; i < joints; ++i)
      gradient[i] = slope_sum[static_cast<std::size_t>(i)] * angle_per_unit[static_cast<std::size_t>(i)];
  return value;
}

double FourierModel::lipschitz_bound(const double* /*center*/, double /*half_width*/) const { return lipschitz_; }

// Algorithm:
// 1. Real-to-complex DFT X[m] of the grid values. FFTW is row-major (last
//    index fastest) and the grid has joint 0 fastest, so the dimensions are
//    passed reversed; FFTW then halves joint 0: m_0 in [0, N_0/2].
// 2. The trigonometric interpolant f(θ) = Σ_k C_k e^{i k·θ} over the
//    continuous frequencies k_i in [-N_i/2, N_i/2], with C_k = w_k X[k mod N] / N.
//    w_k halves once per joint where k_i is an even N_i's Nyquist ±N_i/2: the
//    DFT cannot tell +N_i/2 from -N_i/2, and only sharing it evenly keeps f
//    real between the nodes (a one-sided e^{i N_i/2 θ_i} is real only on
//    them); the shares still sum to X at the nodes, so f interpolates.
// 3. C_{-k} = conj(C_k), so each pair {k, -k} is one real term
//    2 Re C_k cos(k·θ) - 2 Im C_k sin(k·θ) (the DC term: C_0). The canonical k
//    (first non-zero entry positive) has k_0 >= 0, inside FFTW's half spectrum.
// 4. The `keep` largest amplitudes are selected with a bounded heap (the
//    spectrum of a 4-D grid is far larger than any useful K).
FourierModel fit_fourier(const DistanceGrid& grid, std::size_t keep) {
  if (keep == 0) input_error("keep is 0, expected at least 1 coefficient");
  const std::size_t nodes = check_grid(grid);
  const int joints = static_cast<int>(grid.lower.size());

  std::array<int, kFourierMaxJoints> resolution{};
  for (int i = 0; i < joints; ++i) resolution[static_cast<std::size_t>(i)] = grid.resolution[i];
  const int half_first = resolution[0] / 2 + 1;  // FFTW's halved length along joint 0
  const std::size_t spectrum_size = nodes / static_cast<std::size_t>(resolution[0]) *
                                    static_cast<std::size_t>(half_first);

  // fftw_malloc alignment, so the SIMD codelets (and their rounding) do not
  // depend on where the allocator happened to put the buffers.
  const std::unique_ptr<double, FftwFree> samples(fftw_alloc_real(nodes));
  const std::unique_ptr<fftw_complex, FftwFree> spectrum(fftw_alloc_complex(spectrum_size));
  if (!samples || !spectrum)
    throw RuntimeFailure("fourier: cannot allocate FFTW buffers for " + std::to_string(nodes) + " grid nodes");

  std::vector<int> row_major_dims(resolution.rbegin() + (kFourierMaxJoints - joints), resolution.rend());
  const R2cPlan plan(row_major_dims, samples.get(), spectrum.get());
  if (!plan.valid())
    throw RuntimeFailure("fourier: FFTW could not plan a " + std::to_string(joints) + "-D real transform");
  std::copy(grid.values.data(), grid.values.data() + nodes, samples.get());
  plan.execute();

  std::array<int, kFourierMaxJoints> highest{};  // |k_i| <= N_i / 2
  for (std::size_t i = 0; i < kFourierMaxJoints; ++i) highest[i] = resolution[i] / 2;

  std::priority_queue<RankedTerm, std::vector<RankedTerm>, decltype(&ranks_before)> weakest_on_top(ranks_before);
  std::array<int, kFourierMaxJoints> k{};
  for (int i = 1; i < joints; ++i) k[static_cast<std::size_t>(i)] = -highest[static_cast<std::size_t>(i)];
  // Odometer over k_0 in [0, N_0/2] and k_i in [-N_i/2, N_i/2] for i >= 1, joint 0 fastest.
  for (;;) {
    if (canonical(k, joints)) {
      std::size_t flat = 0;
      double weight = 1;
      for (int i = joints - 1; i >= 0; --i) {
        const auto ui = static_cast<std::size_t>(i);
        const int index = k[ui] >= 0 ? k[ui] : k[ui] + resolution[ui];
        const int extent = i == 0 ? half_first : resolution[ui];
        flat = flat * static_cast<std::size_t>(extent) + static_cast<std::size_t>(index);
        if (resolution[ui] % 2 == 0 && std::abs(k[ui]) == highest[ui]) weight *= 0.5;
      }
      const fftw_complex& transformed = spectrum.get()[flat];
      const std::complex<double> coefficient =
          std::complex<double>(transformed[0], transformed[1]) * (weight / static_cast<double>(nodes));
      RankedTerm ranked{};
      ranked.term.frequency = k;
      const bool dc = std::all_of(k.begin(), k.end(), [](int entry) { return entry == 0; });
      ranked.term.cos_amplitude = dc ? coefficient.real() : 2 * coefficient.real();
      ranked.term.sin_amplitude = dc ? 0.0 : -2 * coefficient.imag();
      ranked.amplitude = ranked.term.amplitude();
      if (weakest_on_top.size() < keep) {
        weakest_on_top.push(ranked);
      } else if (ranks_before(ranked, weakest_on_top.top())) {
        weakest_on_top.pop();
        weakest_on_top.push(ranked);
      }
    }
    int i = 0;
    for (; i < joints; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (k[ui] < highest[ui]) {
        ++k[ui];
        break;
      }
      k[ui] = i == 0 ? 0 : -highest[ui];
    }
    if (i == joints) break;
  }

  std::vector<RankedTerm> kept;
  kept.reserve(weakest_on_top.size());
  while (!weakest_on_top.empty()) {
    kept.push_back(weakest_on_top.top());
    weakest_on_top.pop();
  }
  std::reverse(kept.begin(), kept.end());
  std::vector<FourierTerm> terms;
  terms.reserve(kept.size());
  for (const RankedTerm& ranked : kept) terms.push_back(ranked.term);

  return FourierModel(grid.lower, grid.upper - grid.lower, std::move(terms));
}

}  // namespace hycol
