#include "hycol/field_plots.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <string>
#include <utility>

#include "hycol/atomic_file.hpp"
#include "hycol/error.hpp"

namespace hycol {

namespace {

// ---------------------------------------------------------------- PNG ----

// libpng reports errors by longjmp; the handler keeps the message in a plain
// buffer so that nothing with a destructor is live when the jump happens.
struct PngErrorSlot {
  char message[200] = "unknown libpng error";
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* slot = static_cast<PngErrorSlot*>(png_get_error_ptr(png));
  std::snprintf(slot->message, sizeof slot->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

void append_png_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  bool ok = true;
  // An exception must not unwind through libpng's C frames: turn it into a
  // libpng error once the catch block is left.
  try {
    out->append(reinterpret_cast<const char*>(data), length);
  } catch (...) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory");
}

void flush_nothing(png_structp) {}

// Kept apart from encode_png so that no local of a function calling setjmp
// changes after it (the values of such locals are undefined after longjmp).
bool write_png(png_structp png, png_infop info, std::string* out, int width, int height, const std::uint8_t* rgb) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, append_png_bytes, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) png_write_row(png, rgb + static_cast<std::size_t>(y) * stride);
  png_write_end(png, info);
  return true;
}

// ------------------------------------------------------------- colours ----

using Rgb = std::array<std::uint8_t, 3>;

struct Stop {
  double t, r, g, b;
};

// Red colliding, white at 0, blue free (after ColorBrewer RdBu).
constexpr Stop kDiverging[] = {
    {-1.0, 178, 24, 43}, {-0.5, 239, 138, 98}, {0.0, 255, 255, 255}, {0.5, 103, 169, 207}, {1.0, 33, 102, 172}};
// Five stops of matplotlib's viridis: perceptually even enough for an error map.
constexpr Stop kViridis[] = {
    {0.0, 68, 1, 84}, {0.25, 59, 82, 139}, {0.5, 33, 145, 140}, {0.75, 94, 201, 98}, {1.0, 253, 231, 37}};

constexpr Rgb kZeroLevel{30, 30, 30};
constexpr Rgb kTrueFree{200, 200, 200};
constexpr Rgb kTrueCollision{80, 80, 80};
constexpr Rgb kFalsePositive{255, 140, 0};
constexpr Rgb kFalseNegative{255, 0, 255};

template <std::size_t N>
Rgb colour_at(const Stop (&stops)[N], double t) {
  t = std::clamp(t, stops[0].t, stops[N - 1].t);
  std::size_t k = 1;
  while (k + 1 < N && t > stops[k].t) ++k;
  const Stop& a = stops[k - 1];
  const Stop& b = stops[k];
  const double u = (t - a.t) / (b.t - a.t);
  auto mix = [u](double x, double y) { return static_cast<std::uint8_t>(std::lround(x + u * (y - x))); };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

std::string css(const Rgb& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

// ---------------------------------------------------------- the fields ----

enum class Cell { TrueFree, TrueCollision, FalsePositive, FalseNegative };

Cell classify(double truth, double predicted, double offset) {
  const bool colliding = truth < 0;
  const bool predicted_free = predicted - offset > 0;
  if (colliding) return predicted_free ? Cell::FalseNegative : Cell::TrueCollision;
  return predicted_free ? Cell::TrueFree : Cell::FalsePositive;
}

Rgb cell_colour(Cell c) {
  switch (c) {
    case Cell::TrueFree: return kTrueFree;
    case Cell::TrueCollision: return kTrueCollision;
    case Cell::FalsePositive: return kFalsePositive;
    case Cell::FalseNegative: return kFalseNegative;
  }
  return kTrueFree;
}

struct Field {
  int nx = 0, ny = 0;     // nodes along joint 0 and joint 1
  std::vector<double> v;  // joint 0 fastest
};

// Of each pair of 4-neighbours on both sides of 0, the node nearer to it: a
// line one node thick that follows the zero level.
std::vector<bool> zero_level(const Field& f) {
  std::vector<bool> on(f.v.size(), false);
  auto check = [&](std::size_t a, std::size_t b) {
    if ((f.v[a] < 0) == (f.v[b] < 0)) return;
    if (std::abs(f.v[a]) <= std::abs(f.v[b])) on[a] = true;
    if (std::abs(f.v[b]) <= std::abs(f.v[a])) on[b] = true;
  };
  const auto nx = static_cast<std::size_t>(f.nx);
  const auto ny = static_cast<std::size_t>(f.ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = i + nx * j;
      if (i + 1 < nx) check(k, k + 1);
      if (j + 1 < ny) check(k, k + nx);
    }
  return on;
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

// Node (i, j) becomes a scale x scale block, joint 1 increasing upwards.
Image enlarge(const std::vector<Rgb>& nodes, int nx, int ny, int scale) {
  Image im;
  im.width = nx * scale;
  im.height = ny * scale;
  im.rgb.resize(static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3);
  std::size_t o = 0;
  for (int y = 0; y < im.height; ++y) {
    const int j = ny - 1 - y / scale;
    for (int x = 0; x < im.width; ++x) {
      const Rgb& c = nodes[static_cast<std::size_t>(x / scale + nx * j)];
      im.rgb[o++] = c[0];
      im.rgb[o++] = c[1];
      im.rgb[o++] = c[2];
    }
  }
  return im;
}

std::vector<Rgb> signed_colours(const Field& f, double scale) {
  const std::vector<bool> zero = zero_level(f);
  std::vector<Rgb> c(f.v.size());
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = zero[k] ? kZeroLevel : colour_at(kDiverging, f.v[k] / scale);
  return c;
}

// ----------------------------------------------------------------- SVG ----

std::string num(double x) {  // page coordinates: a tenth of a pixel is plenty
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}

std::string val(double x) {  // data values in labels
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100 * x);
  return buf;
}

std::string xml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string text(double x, double y, const std::string& content, const std::string& attributes = "") {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\"" + (attributes.empty() ? "" : " " + attributes) + ">" +
         xml(content) + "</text>\n";
}

std::string line(double x1, double y1, double x2, double y2, const std::string& attributes) {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" + num(y2) + "\" " +
         attributes + "/>\n";
}

std::string rect(double x, double y, double w, double h, const std::string& attributes) {
  return "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" + num(h) + "\" " +
         attributes + "/>\n";
}

// Round steps (1, 2 or 5 times a power of ten), about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double step = (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * magnitude;
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; ++k)
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);  // no "-0" and no 1e-17
  return ticks;
}

struct Range {
  double lo, hi;
};

// A plot area on the page and the data ranges it shows.
struct Frame {
  double x, y, w, h;
  Range rx, ry;
  double px(double v) const { return x + (v - rx.lo) / (rx.hi - rx.lo) * w; }
  double py(double v) const { return y + h - (v - ry.lo) / (ry.hi - ry.lo) * h; }  // upwards
};

std::string axes(const Frame& f, const std::string& xlabel, const std::string& ylabel) {
  std::string s = rect(f.x, f.y, f.w, f.h, "fill=\"none\" stroke=\"#000\" stroke-width=\"1\"");
  for (const double t : nice_ticks(f.rx.lo, f.rx.hi, 5)) {
    const double x = f.px(t);
    s += line(x, f.y + f.h, x, f.y + f.h + 5, "stroke=\"#000\"");
    s += text(x, f.y + f.h + 18, val(t), "font-size=\"11\" text-anchor=\"middle\"");
  }
  for (const double t : nice_ticks(f.ry.lo, f.ry.hi, 5)) {
    const double y = f.py(t);
    s += line(f.x - 5, y, f.x, y, "stroke=\"#000\"");
    s += text(f.x - 8, y + 4, val(t), "font-size=\"11\" text-anchor=\"end\"");
  }
  s += text(f.x + f.w / 2, f.y + f.h + 36, xlabel, "font-size=\"13\" text-anchor=\"middle\"");
  const double lx = f.x - 48;
  const double ly = f.y + f.h / 2;
  s += text(lx, ly, ylabel,
            "font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 " + num(lx) + " " + num(ly) + ")\"");
  return s;
}

// Panels are kPanelW x kPanelH; the plot area leaves room for the title above
// and the ticks and labels below and to the left.
constexpr double kPanelW = 460, kPanelH = 450;
constexpr double kPlotLeft = 70, kPlotTop = 40, kPlotW = 360, kPlotH = 350;
constexpr double kHeader = 50;

std::string panel_title(double x, double y, const std::string& title) {
  return text(x + kPanelW / 2, y + 24, title, "font-size=\"15\" text-anchor=\"middle\" font-weight=\"bold\"");
}

struct GridGeometry {
  int nx, ny, scale;
  Range rx, ry;  // cell-centred: node j covers lower + (j ± 1/2) * step
};

std::string image_panel(double x, double y, const std::string& title, const std::string& file,
                        const GridGeometry& g, const std::vector<std::string>& names) {
  // The PNG's aspect is that of the node counts; fit it into the plot area.
  const double aspect = static_cast<double>(g.nx) / g.ny;
  const double w = std::min(kPlotW, kPlotH * aspect);
  const double h = w / aspect;
  const Frame f{x + kPlotLeft + (kPlotW - w) / 2, y + kPlotTop + (kPlotH - h) / 2, w, h, g.rx, g.ry};
  std::string s = panel_title(x, y, title);
  s += "<image x=\"" + num(f.x) + "\" y=\"" + num(f.y) + "\" width=\"" + num(w) + "\" height=\"" + num(h) +
       "\" href=\"" + file + "\" xlink:href=\"" + file +
       "\" preserveAspectRatio=\"none\" style=\"image-rendering:optimizeSpeed;image-rendering:pixelated\"/>\n";
  s += axes(f, names[0], names[1]);
  return s;
}

struct Counts {
  std::size_t n[4] = {0, 0, 0, 0};
  void add(Cell c) { ++n[static_cast<int>(c)]; }
  std::size_t operator[](Cell c) const { return n[static_cast<int>(c)]; }
  std::size_t total() const { return n[0] + n[1] + n[2] + n[3]; }
};

struct ScatterData {
  std::vector<double> truth, predicted;
  std::size_t available = 0;  // test points before subsampling
  Counts counts;
};

constexpr std::size_t kMaxScatterPoints = 20000;

// Scatter contents in local coordinates 0..kPanelW x 0..kPanelH, so that the
// same text is the standalone file and the page's inline panel.
std::string scatter_panel(const ScatterData& d, double offset, Range fallback) {
  double lo = std::min({0.0, offset, fallback.lo});
  double hi = std::max({0.0, offset, fallback.hi});
  for (std::size_t k = 0; k < d.truth.size(); ++k) {
    lo = std::min({lo, d.truth[k], d.predicted[k]});
    hi = std::max({hi, d.truth[k], d.predicted[k]});
  }
  const double pad = hi > lo ? 0.05 * (hi - lo) : 1.0;
  const Range r{lo - pad, hi + pad};
  // Square, so that the diagonal is at 45°.
  const double side = std::min(kPlotW, kPlotH);
  const Frame f{kPlotLeft + (kPlotW - side) / 2, kPlotTop, side, side, r, r};

  std::string s = panel_title(0, 0, "d\u0302 against d_S on test points");
  s += "<clipPath id=\"scatter-clip\">" + rect(f.x, f.y, f.w, f.h, "") + "</clipPath>\n";
  s += "<g clip-path=\"url(#scatter-clip)\">\n";
  s += line(f.px(0), f.y, f.px(0), f.y + f.h, "stroke=\"#bbb\" stroke-width=\"1\"");
  s += line(f.x, f.py(0), f.x + f.w, f.py(0), "stroke=\"#bbb\" stroke-width=\"1\"");

  // Reference lines under the points, which would otherwise hide an exact fit.
  s += line(f.px(r.lo), f.py(r.lo), f.px(r.hi), f.py(r.hi), "stroke=\"#000\" stroke-width=\"1\"");
  s += line(f.x, f.py(offset), f.x + f.w, f.py(offset),
            "stroke=\"#000\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\"");
  // Zero-length subpaths with round caps are dots: a few bytes per point
  // where circles would take forty. Misclassified points are drawn last.
  const std::pair<Cell, Rgb> layers[] = {{Cell::TrueFree, colour_at(kDiverging, 0.8)},
                                         {Cell::TrueCollision, colour_at(kDiverging, -0.8)},
                                         {Cell::FalsePositive, kFalsePositive},
                                         {Cell::FalseNegative, kFalseNegative}};
  for (const auto& [cell, colour] : layers) {
    std::string path;
    for (std::size_t k = 0; k < d.truth.size(); ++k) {
      if (classify(d.truth[k], d.predicted[k], offset) != cell) continue;
      path += "M" + num(f.px(d.truth[k])) + " " + num(f.py(d.predicted[k])) + "h0";
    }
    if (path.empty()) continue;
    s += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + css(colour) +
         "\" stroke-width=\"2.5\" stroke-linecap=\"round\" stroke-opacity=\"0.6\"/>\n";
  }
  s += "</g>\n";
  s += text(f.x + f.w - 4, f.py(r.hi) + 14, "d\u0302 = d_S", "font-size=\"11\" text-anchor=\"end\"");
  s += text(f.x + f.w - 4, f.py(offset) - 4, "d\u0302 = offset = " + val(offset),
            "font-size=\"11\" text-anchor=\"end\"");

  // Legend in the upper left: colliding yet predicted far from it, which a
  // usable model leaves empty, so it hides few points.
  const double lx = f.x + 8;
  double ly = f.y + 18;
  s += rect(f.x + 3, f.y + 3, 190, 4 * 14 + 8, "fill=\"#fff\" fill-opacity=\"0.8\"");
  const char* labels[] = {"free, predicted free", "colliding, predicted colliding", "false positive (lost range)",
                          "false negative (missed)"};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& [cell, colour] = layers[i];
    s += rect(lx, ly - 8, 8, 8, "fill=\"" + css(colour) + "\"");
    s += text(lx + 12, ly, std::string(labels[i]) + ": " + std::to_string(d.counts[cell]), "font-size=\"10\"");
    ly += 14;
  }
  s += axes(f, "true d_S", "predicted d\u0302");
  s += text(kPanelW / 2, kPanelH - 4,
            std::to_string(d.truth.size()) + " of " + std::to_string(d.available) + " test points",
            "font-size=\"11\" text-anchor=\"middle\" fill=\"#555\"");
  return s;
}

std::string gradient(const std::string& id, const Stop* stops, std::size_t n, double lo, double hi) {
  std::string s = "<linearGradient id=\"" + id + "\" x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    const Rgb c{static_cast<std::uint8_t>(stops[k].r), static_cast<std::uint8_t>(stops[k].g),
                static_cast<std::uint8_t>(stops[k].b)};
    s += "<stop offset=\"" + val((stops[k].t - lo) / (hi - lo)) + "\" stop-color=\"" + css(c) + "\"/>\n";
  }
  return s + "</linearGradient>\n";
}

std::string colour_bar(double x, double y, double w, const std::string& id, Range r, const std::string& label) {
  std::string s = text(x, y - 8, label, "font-size=\"12\"");
  s += rect(x, y, w, 16, "fill=\"url(#" + id + ")\" stroke=\"#000\" stroke-width=\"0.8\"");
  for (const double t : nice_ticks(r.lo, r.hi, 4)) {
    const double tx = x + (t - r.lo) / (r.hi - r.lo) * w;
    s += line(tx, y + 16, tx, y + 21, "stroke=\"#000\"");
    s += text(tx, y + 33, val(t), "font-size=\"11\" text-anchor=\"middle\"");
  }
  return s;
}

struct Summary {
  const DistanceModel* model;
  int nx, ny;
  double offset, signed_scale, max_error, rms_error;
  Counts grid;
  const ScatterData* scatter;
};

std::string legend_panel(double x, double y, const Summary& m) {
  std::string s = panel_title(x, y, "scales and counts");
  const double bx = x + 40, bw = kPanelW - 80;
  s += colour_bar(bx, y + 70, bw, "fig5-signed", {-m.signed_scale, m.signed_scale}, "signed distance d_S, d\u0302");
  s += text(bx, y + 118, "colliding", "font-size=\"11\" fill=\"" + css(colour_at(kDiverging, -1)) + "\"");
  s += text(bx + bw, y + 118, "free",
            "font-size=\"11\" text-anchor=\"end\" fill=\"" + css(colour_at(kDiverging, 1)) + "\"");
  s += rect(bx + bw / 2 - 25, y + 110, 12, 8, "fill=\"" + css(kZeroLevel) + "\"");
  s += text(bx + bw / 2 - 9, y + 118, "zero level", "font-size=\"11\"");
  // An exact model has no error to scale by; the bar still needs a range.
  s += colour_bar(bx, y + 160, bw, "fig5-error", {0, m.max_error > 0 ? m.max_error : 1.0},
                  "absolute error |d\u0302 \u2212 d_S|");

  double ly = y + 240;
  s += text(bx, ly, "grid classification, d\u0302 \u2212 offset > 0: predicted free", "font-size=\"12\"");
  ly += 20;
  const std::pair<Cell, const char*> rows[] = {{Cell::TrueFree, "free, predicted free"},
                                               {Cell::TrueCollision, "colliding, predicted colliding"},
                                               {Cell::FalsePositive, "false positive (free, lost range)"},
                                               {Cell::FalseNegative, "false negative (colliding, predicted free)"}};
  const double total = static_cast<double>(std::max<std::size_t>(1, m.grid.total()));
  for (const auto& [cell, label] : rows) {
    s += rect(bx, ly - 10, 12, 12, "fill=\"" + css(cell_colour(cell)) + "\" stroke=\"#000\" stroke-width=\"0.5\"");
    s += text(bx + 18, ly, std::string(label) + ": " + std::to_string(m.grid[cell]) + " nodes, " +
                               percent(static_cast<double>(m.grid[cell]) / total),
              "font-size=\"11\"");
    ly += 18;
  }
  ly += 8;
  const std::string lines[] = {
      "grid " + std::to_string(m.nx) + " \u00d7 " + std::to_string(m.ny) + " nodes, offset " + val(m.offset),
      "max |d\u0302 \u2212 d_S| " + val(m.max_error) + ", RMS " + val(m.rms_error) + " (grid)",
      "model " + m.model->kind() + " " + m.model->spec() + ", " + std::to_string(m.model->size()) + " " +
          m.model->size_unit(),
      "test: " + std::to_string(m.scatter->counts[Cell::FalseNegative]) + " false negatives, " +
          std::to_string(m.scatter->counts[Cell::FalsePositive]) + " false positives of " +
          std::to_string(m.scatter->truth.size())};
  for (const auto& l : lines) {
    s += text(bx, ly, l, "font-size=\"11\"");
    ly += 16;
  }
  return s;
}

[[noreturn]] void input_error(const std::string& what) { throw InputError("plots: " + what); }

void validate(const FieldPlotInput& in) {
  if (!in.model) input_error("model is missing");
  if (!in.truth) input_error("truth grid is missing");
  if (!in.test) input_error("test set is missing");
  if (in.model->dimension() != 2)
    input_error("model dimension is " + std::to_string(in.model->dimension()) + ", expected 2");
  const DistanceGrid& g = *in.truth;
  if (g.lower.size() != 2 || g.upper.size() != 2 || g.resolution.size() != 2)
    input_error("truth grid has " + std::to_string(g.lower.size()) + "/" + std::to_string(g.upper.size()) + "/" +
                std::to_string(g.resolution.size()) + " lower/upper/resolution entries, expected 2");
  for (int i = 0; i < 2; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (g.resolution[i] < 1) input_error("truth.resolution" + at + " is " + std::to_string(g.resolution[i]));
    if (!std::isfinite(g.lower[i]) || !std::isfinite(g.upper[i]) || !(g.upper[i] > g.lower[i]))
      input_error("truth.upper" + at + " " + val(g.upper[i]) + " is not above truth.lower" + at + " " +
                  val(g.lower[i]));
  }
  const long long expected = static_cast<long long>(g.resolution[0]) * g.resolution[1];
  if (g.values.size() != expected)
    input_error("truth.values has " + std::to_string(g.values.size()) + " entries, expected " +
                std::to_string(g.resolution[0]) + " x " + std::to_string(g.resolution[1]) + " = " +
                std::to_string(expected));
  for (Eigen::Index k = 0; k < g.values.size(); ++k)
    if (!std::isfinite(g.values[k])) input_error("truth.values[" + std::to_string(k) + "] is not finite");
  const DistanceSet& t = *in.test;
  if (t.q.cols() != t.d.size())
    input_error("test has " + std::to_string(t.q.cols()) + " configurations and " + std::to_string(t.d.size()) +
                " distances");
  if (t.size() > 0 && t.q.rows() != 2)
    input_error("test configurations have " + std::to_string(t.q.rows()) + " coordinates, expected 2");
  for (Eigen::Index k = 0; k < t.size(); ++k)
    if (!std::isfinite(t.d[k]) || !t.q.col(k).allFinite())
      input_error("test point " + std::to_string(k) + " is not finite");
  if (!std::isfinite(in.offset)) input_error("offset is not finite");
  if (in.joint_names.size() != 2)
    input_error("joint_names has " + std::to_string(in.joint_names.size()) + " names, expected 2");
}

double evaluate(const DistanceModel& model, const double* q) {
  const double d = model.evaluate(q, nullptr);
  if (!std::isfinite(d))
    throw RuntimeFailure("plots: the model's distance at (" + val(q[0]) + ", " + val(q[1]) + ") is not finite");
  return d;
}

}  // namespace

std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0)
    throw InputError("png: image size " + std::to_string(width) + " x " + std::to_string(height) + " is not positive");
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  if (rgb.size() != expected)
    throw InputError("png: " + std::to_string(rgb.size()) + " bytes for a " + std::to_string(width) + " x " +
                     std::to_string(height) + " RGB image, expected " + std::to_string(expected));
  PngErrorSlot slot;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &slot, on_png_error, on_png_warning);
  if (!png) throw RuntimeFailure("png: cannot create a libpng writer");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw RuntimeFailure("png: cannot create a libpng info structure");
  }
  std::string out;
  const bool ok = write_png(png, info, &out, width, height, rgb.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw RuntimeFailure(std::string("png: ") + slot.message);
  return out;
}

std::vector<std::string> write_field_plots(const std::string& dir, const FieldPlotInput& input) {
  validate(input);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw RuntimeFailure("plots: " + dir + ": not an existing folder");

  const DistanceModel& model = *input.model;
  const DistanceGrid& grid = *input.truth;
  Field truth, predicted;
  truth.nx = predicted.nx = grid.resolution[0];
  truth.ny = predicted.ny = grid.resolution[1];
  truth.v.assign(grid.values.data(), grid.values.data() + grid.values.size());
  predicted.v.resize(truth.v.size());
  for (Eigen::Index k = 0; k < grid.values.size(); ++k) {
    const Eigen::VectorXd q = grid.node(k);
    predicted.v[static_cast<std::size_t>(k)] = evaluate(model, q.data());
  }

  double signed_scale = 0, max_error = 0, sum_sq = 0;
  Counts grid_counts;
  std::vector<Rgb> error_colours(truth.v.size()), class_colours(truth.v.size());
  for (std::size_t k = 0; k < truth.v.size(); ++k) {
    signed_scale = std::max({signed_scale, std::abs(truth.v[k]), std::abs(predicted.v[k])});
    const double e = std::abs(predicted.v[k] - truth.v[k]);
    max_error = std::max(max_error, e);
    sum_sq += e * e;
    const Cell c = classify(truth.v[k], predicted.v[k], input.offset);
    grid_counts.add(c);
    class_colours[k] = cell_colour(c);
  }
  if (!(signed_scale > 0)) signed_scale = 1;  // an all-zero field: any scale draws it white
  const double rms_error = std::sqrt(sum_sq / static_cast<double>(truth.v.size()));
  for (std::size_t k = 0; k < truth.v.size(); ++k) {
    const double e = std::abs(predicted.v[k] - truth.v[k]);
    error_colours[k] = colour_at(kViridis, max_error > 0 ? e / max_error : 0);
  }

  GridGeometry geometry{};
  geometry.nx = truth.nx;
  geometry.ny = truth.ny;
  // The larger side at least 400 px, so that coarse grids stay legible.
  geometry.scale = std::max(1, (400 + std::max(truth.nx, truth.ny) - 1) / std::max(truth.nx, truth.ny));
  const double hx = (grid.upper[0] - grid.lower[0]) / truth.nx;
  const double hy = (grid.upper[1] - grid.lower[1]) / truth.ny;
  geometry.rx = {grid.lower[0] - hx / 2, grid.lower[0] + (truth.nx - 0.5) * hx};
  geometry.ry = {grid.lower[1] - hy / 2, grid.lower[1] + (truth.ny - 0.5) * hy};

  const DistanceSet& test = *input.test;
  ScatterData scatter;
  scatter.available = static_cast<std::size_t>(test.size());
  const std::size_t every = std::max<std::size_t>(1, (scatter.available + kMaxScatterPoints - 1) / kMaxScatterPoints);
  for (std::size_t k = 0; k < scatter.available; k += every) {
    const auto i = static_cast<Eigen::Index>(k);
    const Eigen::Vector2d q = test.q.col(i);
    scatter.truth.push_back(test.d[i]);
    scatter.predicted.push_back(evaluate(model, q.data()));
    scatter.counts.add(classify(test.d[i], scatter.predicted.back(), input.offset));
  }

  const std::filesystem::path folder(dir);
  std::vector<std::string> written;
  auto write = [&](const std::string& name, const std::string& content) {
    const std::string path = (folder / name).string();
    write_file_atomically(path, content);
    written.push_back(path);
  };
  auto write_image = [&](const std::string& name, const std::vector<Rgb>& colours) {
    const Image im = enlarge(colours, geometry.nx, geometry.ny, geometry.scale);
    write(name, encode_png(im.width, im.height, im.rgb));
  };
  write_image("fig5_truth.png", signed_colours(truth, signed_scale));
  write_image("fig5_model.png", signed_colours(predicted, signed_scale));
  write_image("fig5_error.png", error_colours);
  write_image("fig5_classification.png", class_colours);

  const Range fallback{*std::min_element(truth.v.begin(), truth.v.end()),
                       *std::max_element(truth.v.begin(), truth.v.end())};
  const std::string scatter_body = scatter_panel(scatter, input.offset, fallback);
  const std::string size = "width=\"" + num(kPanelW) + "\" height=\"" + num(kPanelH) + "\" viewBox=\"0 0 " +
                           num(kPanelW) + " " + num(kPanelH) + "\"";
  write("fig5_scatter.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" " + size +
                                " font-family=\"sans-serif\">\n" + rect(0, 0, kPanelW, kPanelH, "fill=\"#fff\"") +
                                scatter_body + "</svg>\n");

  const double page_w = 3 * kPanelW, page_h = kHeader + 2 * kPanelH;
  std::string page = "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" +
                     num(page_w) + "\" height=\"" + num(page_h) + "\" viewBox=\"0 0 " + num(page_w) + " " +
                     num(page_h) + "\" font-family=\"sans-serif\">\n";
  page += "<defs>\n";
  page += gradient("fig5-signed", kDiverging, std::size(kDiverging), -1, 1);
  page += gradient("fig5-error", kViridis, std::size(kViridis), 0, 1);
  page += "</defs>\n";
  page += rect(0, 0, page_w, page_h, "fill=\"#fff\"");
  page += text(page_w / 2, 32, input.title, "font-size=\"20\" text-anchor=\"middle\"");
  const double row2 = kHeader + kPanelH;
  page += image_panel(0, kHeader, "ground truth d_S", "fig5_truth.png", geometry, input.joint_names);
  page += image_panel(kPanelW, kHeader, "model d\u0302", "fig5_model.png", geometry, input.joint_names);
  page += image_panel(2 * kPanelW, kHeader, "absolute error |d\u0302 \u2212 d_S|", "fig5_error.png", geometry,
                      input.joint_names);
  page += image_panel(0, row2, "classification at offset " + val(input.offset), "fig5_classification.png", geometry,
                      input.joint_names);
  page += "<svg x=\"" + num(kPanelW) + "\" y=\"" + num(row2) + "\" " + size + ">\n" + scatter_body + "</svg>\n";
  const Summary summary{&model,      truth.nx,  truth.ny,    input.offset, signed_scale,
                        max_error,   rms_error, grid_counts, &scatter};
  page += legend_panel(2 * kPanelW, row2, summary);
  page += "</svg>\n";
  write("fig5.svg", page);
  return written;
}

}  // namespace hycol
