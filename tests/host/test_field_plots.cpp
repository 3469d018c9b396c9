// Fig. 5 pictures of a 2-D distance model, on analytic fields whose
// classification is known node by node.
#include <gtest/gtest.h>
#include <png.h>
#include <tinyxml.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>

#include "hycol/field_plots.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

// d̂ = f(q) + shift for an analytic f: the exact field, or one biased up.
class AnalyticModel : public hycol::DistanceModel {
 public:
  AnalyticModel(std::function<double(double, double)> f, double shift = 0, int dimension = 2)
      : f_(std::move(f)), shift_(shift), dimension_(dimension) {}
  int dimension() const override { return dimension_; }
  double evaluate(const double* q, double* gradient) const override {
    if (gradient) gradient[0] = gradient[1] = 0;  // unused by the pictures
    return f_(q[0], q[1]) + shift_;
  }
  double lipschitz_bound(const double*, double) const override { return 1; }
  std::string kind() const override { return "analytic"; }
  std::string spec() const override { return "test"; }
  std::size_t size() const override { return 0; }
  std::string size_unit() const override { return "parameters"; }

 private:
  std::function<double(double, double)> f_;
  double shift_;
  int dimension_;
};

// Signed distance to the circle of radius 1 around (0.3, -0.2): colliding inside.
double circle(double x, double y) { return std::hypot(x - 0.3, y + 0.2) - 1.0; }

hycol::DistanceGrid make_grid(const std::function<double(double, double)>& f, int nx, int ny) {
  hycol::DistanceGrid g;
  g.lower = Eigen::Vector2d(-2.0, -1.5);
  g.upper = Eigen::Vector2d(2.0, 1.5);
  g.resolution.resize(2);  // element-wise: GCC 12 warns (wrongly) on a Vector2i copy
  g.resolution << nx, ny;
  g.values.resize(nx * ny);
  for (Eigen::Index k = 0; k < g.values.size(); ++k) {
    const Eigen::VectorXd q = g.node(k);
    g.values[k] = f(q[0], q[1]);
  }
  return g;
}

hycol::DistanceSet make_test_set(const std::function<double(double, double)>& f, int n) {
  hycol::DistanceSet s;
  s.q.resize(2, n);
  s.d.resize(n);
  s.witness = Eigen::MatrixXd::Zero(2, n);
  for (int k = 0; k < n; ++k) {
    // A deterministic scatter over the box (golden-ratio sequence).
    const double u = std::fmod(0.5 + k * 0.6180339887498949, 1.0);
    const double v = std::fmod(0.5 + k * 0.7548776662466927, 1.0);
    s.q(0, k) = -2.0 + 4.0 * u;
    s.q(1, k) = -1.5 + 3.0 * v;
    s.d[k] = f(s.q(0, k), s.q(1, k));
  }
  return s;
}

struct Decoded {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const auto o = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return {rgb[o], rgb[o + 1], rgb[o + 2]};
  }
  std::size_t count(std::array<std::uint8_t, 3> c) const {
    std::size_t n = 0;
    for (std::size_t o = 0; o + 2 < rgb.size(); o += 3)
      if (rgb[o] == c[0] && rgb[o + 1] == c[1] && rgb[o + 2] == c[2]) ++n;
    return n;
  }
};

// With libpng's own reader, independent of the encoder under test.
Decoded decode_png(const std::string& bytes) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  Decoded d;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    ADD_FAILURE() << "libpng cannot read the PNG: " << image.message;
    return d;
  }
  image.format = PNG_FORMAT_RGB;
  d.width = static_cast<int>(image.width);
  d.height = static_cast<int>(image.height);
  d.rgb.resize(static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height) * 3);
  if (!png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr)) {
    ADD_FAILURE() << "libpng cannot decode the PNG: " << image.message;
    png_image_free(&image);
    return {};
  }
  return d;
}

std::uint32_t big_endian(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

constexpr std::array<std::uint8_t, 3> kFalsePositive{255, 140, 0};
constexpr std::array<std::uint8_t, 3> kFalseNegative{255, 0, 255};
constexpr std::array<std::uint8_t, 3> kZeroLevel{30, 30, 30};

struct Fixture {
  AnalyticModel model;
  hycol::DistanceGrid grid;
  hycol::DistanceSet test;
  hycol::FieldPlotInput input;
  Fixture(std::function<double(double, double)> f, double shift, double offset, int nx = 40, int ny = 30,
          int points = 500)
      : model(f, shift), grid(make_grid(f, nx, ny)), test(make_test_set(f, points)) {
    input.model = &model;
    input.truth = &grid;
    input.test = &test;
    input.offset = offset;
    input.joint_names = {"FL_HAA", "FL_HFE"};
    input.title = "robot a|b <[4,20,1]> & more";
  }
};

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }
bool ends_with(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

TEST(FieldPlots, EncodePngRoundTripsThroughLibpngsReader) {
  const int w = 5, h = 3;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 17 + 3);
  const std::string png = hycol::encode_png(w, h, rgb);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(big_endian(png, 16), 5u);
  EXPECT_EQ(big_endian(png, 20), 3u);
  EXPECT_EQ(png[24], 8);  // bit depth
  EXPECT_EQ(png[25], 2);  // colour type RGB
  const Decoded d = decode_png(png);
  EXPECT_EQ(d.width, w);
  EXPECT_EQ(d.height, h);
  EXPECT_EQ(d.rgb, rgb);
}

TEST(FieldPlots, EncodePngRejectsSizesThatDisagree) {
  EXPECT_NE(hycol::test::input_error([] { hycol::encode_png(2, 2, std::vector<std::uint8_t>(11)); }).find("12"),
            std::string::npos);
  EXPECT_NE(hycol::test::input_error([] { hycol::encode_png(0, 2, {}); }).find("not positive"), std::string::npos);
}

TEST(FieldPlots, WritesTheSixFilesAtTheDocumentedSizes) {
  Fixture fx(circle, 0, 0.1);
  const std::string dir = hycol::test::temp_dir("fig5");
  const auto files = hycol::write_field_plots(dir, fx.input);
  const std::vector<std::string> names{"fig5_truth.png",          "fig5_model.png",   "fig5_error.png",
                                       "fig5_classification.png", "fig5_scatter.svg", "fig5.svg"};
  ASSERT_EQ(files.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(files[i], (fs::path(dir) / names[i]).string());
    EXPECT_GT(fs::file_size(files[i]), 100u) << files[i];
  }
  // 40 x 30 nodes, enlarged 10 times so that the wider side reaches 400 px.
  for (std::size_t i = 0; i < 4; ++i) {
    const Decoded d = decode_png(hycol::test::read_file(files[i]));
    EXPECT_EQ(d.width, 400) << names[i];
    EXPECT_EQ(d.height, 300) << names[i];
  }
  // Nothing but the atomic writer's results: no temporary files left behind.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, names.size());
}

TEST(FieldPlots, LargeOffsetLosesRangeButMissesNoCollision) {
  Fixture fx(circle, 0, 0.3);
  const std::string dir = hycol::test::temp_dir("fig5");
  hycol::write_field_plots(dir, fx.input);
  const Decoded d = decode_png(hycol::test::read_file(dir + "/fig5_classification.png"));
  EXPECT_EQ(d.count(kFalseNegative), 0u);
  // Free nodes with d_S <= offset are predicted colliding: each is a 10x10 block.
  std::size_t lost = 0;
  for (Eigen::Index k = 0; k < fx.grid.values.size(); ++k)
    if (fx.grid.values[k] >= 0 && fx.grid.values[k] <= 0.3) ++lost;
  ASSERT_GT(lost, 0u);
  EXPECT_EQ(d.count(kFalsePositive), lost * 100);
  // An exact model has no error to scale by: still no NaN coordinates.
  const std::string page = hycol::test::read_file(dir + "/fig5.svg");
  EXPECT_EQ(page.find("nan"), std::string::npos);
  EXPECT_EQ(page.find("inf"), std::string::npos);
}

TEST(FieldPlots, ModelShiftedUpMissesTheShallowCollisions) {
  Fixture fx(circle, 0.25, 0.0);
  const std::string dir = hycol::test::temp_dir("fig5");
  hycol::write_field_plots(dir, fx.input);
  const Decoded d = decode_png(hycol::test::read_file(dir + "/fig5_classification.png"));
  std::size_t missed = 0;
  for (Eigen::Index k = 0; k < fx.grid.values.size(); ++k)
    if (fx.grid.values[k] < 0 && fx.grid.values[k] + 0.25 > 0) ++missed;
  ASSERT_GT(missed, 0u);
  EXPECT_EQ(d.count(kFalseNegative), missed * 100);
  EXPECT_EQ(d.count(kFalsePositive), 0u);  // d̂ > d_S >= 0 on every free node
}

TEST(FieldPlots, JointOneIncreasesUpwardsAndJointZeroToTheRight) {
  // d = q1 + 0.5 q0: colliding at the bottom left, free at the top right.
  const auto plane = [](double x, double y) { return y + 0.5 * x; };
  Fixture fx(plane, 0, 0.0, 20, 16);
  const std::string dir = hycol::test::temp_dir("fig5");
  hycol::write_field_plots(dir, fx.input);
  const Decoded d = decode_png(hycol::test::read_file(dir + "/fig5_truth.png"));
  ASSERT_EQ(d.width, 400);  // 20 nodes, 20 times
  ASSERT_EQ(d.height, 320);
  const auto top_right = d.at(d.width - 1, 0);
  const auto bottom_left = d.at(0, d.height - 1);
  EXPECT_GT(top_right[2], top_right[0] + 50) << "free should be blue";
  EXPECT_GT(bottom_left[0], bottom_left[2] + 50) << "colliding should be red";
  // The zero level is drawn, and thin: one node per crossing pair, so fewer
  // nodes than rows plus columns (each node is 20 x 20 px).
  EXPECT_GT(d.count(kZeroLevel), 0u);
  EXPECT_LE(d.count(kZeroLevel), static_cast<std::size_t>((20 + 16) * 400));
}

TEST(FieldPlots, PagesAreWellFormedAndReferToTheImages) {
  // More test points than plotted: every 3rd of 50,000 is 16,667 <= 20,000.
  Fixture fx(circle, 0.1, 0.05, 40, 30, 50000);
  const std::string dir = hycol::test::temp_dir("fig5");
  hycol::write_field_plots(dir, fx.input);
  const std::string page = hycol::test::read_file(dir + "/fig5.svg");
  const std::string scatter = hycol::test::read_file(dir + "/fig5_scatter.svg");
  for (const std::string* s : {&page, &scatter}) {
    EXPECT_TRUE(starts_with(*s, "<svg"));
    EXPECT_TRUE(ends_with(*s, "</svg>\n"));
    TiXmlDocument doc;
    doc.Parse(s->c_str(), nullptr, TIXML_ENCODING_UTF8);
    ASSERT_FALSE(doc.Error()) << doc.ErrorDesc() << " at row " << doc.ErrorRow() << ", col " << doc.ErrorCol();
    EXPECT_STREQ(doc.RootElement()->Value(), "svg");
  }
  for (const char* png : {"fig5_truth.png", "fig5_model.png", "fig5_error.png", "fig5_classification.png"})
    EXPECT_NE(page.find(std::string("href=\"") + png + "\""), std::string::npos) << png;
  EXPECT_NE(page.find("robot a|b &lt;[4,20,1]&gt; &amp; more"), std::string::npos);
  EXPECT_NE(page.find(">FL_HAA<"), std::string::npos);
  EXPECT_NE(page.find(">FL_HFE<"), std::string::npos);
  EXPECT_NE(page.find("linearGradient"), std::string::npos);
  EXPECT_NE(scatter.find("16667 of 50000 test points"), std::string::npos);
  // The scatter is inline in the page, not referenced.
  EXPECT_EQ(page.find("fig5_scatter.svg"), std::string::npos);
  EXPECT_NE(page.find("16667 of 50000 test points"), std::string::npos);
  // Shifted up by 0.1 with offset 0.05: test points with -0.05 < d_S < 0 are
  // false negatives, drawn in magenta.
  EXPECT_NE(scatter.find("stroke=\"#ff00ff\""), std::string::npos);
}

TEST(FieldPlots, RejectsInputsThatAreNotTwoDimensional) {
  const std::string dir = hycol::test::temp_dir("fig5");
  using hycol::test::input_error;
  {
    Fixture fx(circle, 0, 0);
    AnalyticModel three(circle, 0, 3);
    fx.input.model = &three;
    const std::string m = input_error([&] { hycol::write_field_plots(dir, fx.input); });
    EXPECT_TRUE(starts_with(m, "plots: ")) << m;
    EXPECT_NE(m.find("dimension is 3"), std::string::npos) << m;
  }
  {
    Fixture fx(circle, 0, 0);
    fx.grid.values.conservativeResize(fx.grid.values.size() - 1);
    const std::string m = input_error([&] { hycol::write_field_plots(dir, fx.input); });
    EXPECT_NE(m.find("truth.values has 1199 entries, expected 40 x 30 = 1200"), std::string::npos) << m;
  }
  {
    Fixture fx(circle, 0, 0);
    fx.grid.lower = Eigen::Vector3d(-2, -1.5, 0);
    const std::string m = input_error([&] { hycol::write_field_plots(dir, fx.input); });
    EXPECT_NE(m.find("truth grid"), std::string::npos) << m;
  }
  {
    Fixture fx(circle, 0, 0);
    fx.grid.upper[1] = fx.grid.lower[1];
    const std::string m = input_error([&] { hycol::write_field_plots(dir, fx.input); });
    EXPECT_NE(m.find("truth.upper[1]"), std::string::npos) << m;
  }
  {
    Fixture fx(circle, 0, 0);
    fx.input.joint_names.pop_back();
    const std::string m = input_error([&] { hycol::write_field_plots(dir, fx.input); });
    EXPECT_NE(m.find("joint_names"), std::string::npos) << m;
  }
  {
    Fixture fx(circle, 0, 0);
    fx.test.q.conservativeResize(3, Eigen::NoChange);
    const std::string m = input_error([&] { hycol::write_field_plots(dir, fx.input); });
    EXPECT_NE(m.find("test configurations have 3 coordinates"), std::string::npos) << m;
  }
  // Nothing written on the way to an error.
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(FieldPlots, MissingFolderIsARuntimeFailure) {
  Fixture fx(circle, 0, 0);
  const std::string dir = hycol::test::temp_dir("fig5") + "/absent";
  EXPECT_THROW(hycol::write_field_plots(dir, fx.input), hycol::RuntimeFailure);
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
