#include "hycol/levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

namespace hycol {

namespace {

constexpr Eigen::Index kRowBlock = 256;
constexpr Eigen::Index kTile = 4;  // rows of H per pass over a column of J

// Rows [i0, i0 + kTile) of H and g, summed over every row block in order.
void normal_equations_tile(const double* jac, const double* r, Eigen::Index m, Eigen::Index p, Eigen::Index i0,
                           Eigen::MatrixXd& h, Eigen::VectorXd& g) {
  const Eigen::Index rows = std::min(kTile, p - i0);
  for (Eigen::Index b0 = 0; b0 < m; b0 += kRowBlock) {
    const Eigen::Index len = std::min(kRowBlock, m - b0);
    const double* a[kTile];
    for (Eigen::Index t = 0; t < kTile; ++t) a[t] = jac + std::min(i0 + t, p - 1) * m + b0;
    // Four independent sequential sums share each load of column j (a
    // missing row past p repeats the last and is dropped).
    for (Eigen::Index j = i0; j <= p; ++j) {
      const double* c = j < p ? jac + j * m + b0 : r + b0;  // column p: g = Jᵀr
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      for (Eigen::Index k = 0; k < len; ++k) {
        const double v = c[k];
        s0 += a[0][k] * v;
        s1 += a[1][k] * v;
        s2 += a[2][k] * v;
        s3 += a[3][k] * v;
      }
      const double s[kTile] = {s0, s1, s2, s3};
      for (Eigen::Index t = 0; t < rows; ++t) {
        if (j == p) g[i0 + t] += s[t];
        else if (j >= i0 + t) h(i0 + t, j) += s[t];
      }
    }
  }
}

double half_squared_norm(const Eigen::VectorXd& r) {
  double s = 0;
  for (Eigen::Index k = 0; k < r.size(); ++k) s += r[k] * r[k];
  return 0.5 * s;
}

double norm(const Eigen::VectorXd& v) { return std::sqrt(2 * half_squared_norm(v)); }

std::string message(const char* what, double value) {
  char text[160];
  std::snprintf(text, sizeof text, "%s (%.3g)", what, value);
  return text;
}

}  // namespace

void normal_equations(const double* jacobian, const double* r, Eigen::Index m, Eigen::Index p, unsigned threads,
                      Eigen::MatrixXd* h, Eigen::VectorXd* g) {
  h->setZero(p, p);
  g->setZero(p);
  const Eigen::Index tiles = (p + kTile - 1) / kTile;
  const unsigned t = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(tiles)));
  // Tile k goes to thread k mod t: the tiles' costs fall with k, so
  // interleaving balances them. Each entry is computed by one thread, the same
  // way whichever thread it is.
  auto work = [&](unsigned w) {
    for (Eigen::Index k = w; k < tiles; k += t) normal_equations_tile(jacobian, r, m, p, k * kTile, *h, *g);
  };
  if (t == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < t; ++w) pool.emplace_back(work, w);
    for (std::thread& th : pool) th.join();
  }
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < i; ++j) (*h)(i, j) = (*h)(j, i);
}

bool cholesky_solve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, Eigen::VectorXd* x) {
  const Eigen::Index n = a.rows();
  // Upper factor U (Aᵀ... = UᵀU), row by row: U(i, j) for j >= i.
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double d = a(i, i);
    for (Eigen::Index k = 0; k < i; ++k) d -= u(k, i) * u(k, i);
    if (!(d > 0) || !std::isfinite(d)) return false;
    const double uii = std::sqrt(d);
    u(i, i) = uii;
    for (Eigen::Index j = i + 1; j < n; ++j) {
      double s = a(i, j);
      for (Eigen::Index k = 0; k < i; ++k) s -= u(k, i) * u(k, j);
      u(i, j) = s / uii;
    }
  }
  // Uᵀ y = b, then U x = y.
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = b[i];
    for (Eigen::Index k = 0; k < i; ++k) s -= u(k, i) * y[k];
    y[i] = s / u(i, i);
  }
  x->resize(n);
  for (Eigen::Index i = n; i-- > 0;) {
    double s = y[i];
    for (Eigen::Index k = i + 1; k < n; ++k) s -= u(i, k) * (*x)[k];
    (*x)[i] = s / u(i, i);
  }
  return x->allFinite();
}

LevenbergMarquardtSummary levenberg_marquardt(const LeastSquaresProblem& problem, Eigen::VectorXd& x,
                                              const LevenbergMarquardtOptions& o, const IterationCallback& callback) {
  const Eigen::Index m = problem.residuals, p = problem.parameters;
  LevenbergMarquardtSummary s;
  Eigen::VectorXd r(m), r_new(m), step(p), g(p), candidate(p);
  Eigen::MatrixXd jac(m, p), h(p, p), damped(p, p);
  if (!problem.evaluate(x.data(), r.data(), jac.data())) {
    s.termination = "the residuals or the Jacobian at the start are not finite";
    return s;
  }
  double cost = half_squared_norm(r);
  s.initial_cost = s.final_cost = cost;
  s.usable = true;
  normal_equations(jac.data(), r.data(), m, p, o.threads, &h, &g);
  double radius = o.initial_radius, decrease = 2;
  constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32, kMaxRadius = 1e16, kMinRadius = 1e-32;
  constexpr double kMinRelativeDecrease = 1e-3;
  s.termination = "maximum number of iterations reached";
  for (int it = 0; it < o.max_iterations; ++it) {
    const double gmax = g.cwiseAbs().maxCoeff();
    if (gmax <= o.gradient_tolerance) {
      s.termination = message("gradient tolerance reached: max |J^T r|", gmax);
      break;
    }
    if (radius < kMinRadius) {
      s.termination = "trust region radius below its minimum";
      break;
    }
    damped = h;
    for (Eigen::Index i = 0; i < p; ++i) damped(i, i) += std::clamp(h(i, i), kMinDiagonal, kMaxDiagonal) / radius;
    ++s.iterations;
    bool accepted = false;
    if (cholesky_solve(damped, -g, &step)) {
      if (norm(step) <= o.parameter_tolerance * (norm(x) + o.parameter_tolerance)) {
        s.termination = message("parameter tolerance reached: |step|", norm(step));
        break;
      }
      candidate = x + step;
      // The linear model's decrease, -(gᵀδ + ½ δᵀHδ).
      double quadratic = 0;
      for (Eigen::Index i = 0; i < p; ++i) {
        double hs = 0;
        for (Eigen::Index j = 0; j < p; ++j) hs += h(i, j) * step[j];
        quadratic += step[i] * (g[i] + 0.5 * hs);
      }
      const double model_decrease = -quadratic;
      if (model_decrease > 0 && problem.evaluate(candidate.data(), r_new.data(), nullptr)) {
        const double new_cost = half_squared_norm(r_new);
        const double quality = (cost - new_cost) / model_decrease;
        if (quality > kMinRelativeDecrease) {
          accepted = true;
          ++s.accepted;
          const double change = cost - new_cost;
          x = candidate;
          const double q = 2 * quality - 1;
          radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1 - q * q * q));
          decrease = 2;
          if (!problem.evaluate(x.data(), r.data(), jac.data())) {
            s.termination = "the Jacobian at an accepted step is not finite";
            s.final_cost = new_cost;
            break;
          }
          cost = half_squared_norm(r);
          s.final_cost = cost;
          if (callback) callback(s.iterations, cost);
          if (std::abs(change) <= o.function_tolerance * (cost + change)) {
            s.termination = message("function tolerance reached: |cost change| / cost", change / (cost + change));
            break;
          }
          normal_equations(jac.data(), r.data(), m, p, o.threads, &h, &g);
        }
      }
    }
    if (!accepted) {
      radius /= decrease;
      decrease *= 2;
      if (callback) callback(s.iterations, cost);
    }
  }
  return s;
}

}  // namespace hycol
