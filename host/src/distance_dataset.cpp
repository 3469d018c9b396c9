#include "hycol/det_math.hpp"
#include "hycol/distance_dataset.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hycol/atomic_file.hpp"
#include "hycol/error.hpp"
#include "hycol/npy.hpp"
#include "hycol/parallel.hpp"

namespace hycol {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Generator tags: each set draws from its own stream.
enum : std::uint64_t { kTrainStream = 101, kValidationStream = 102, kTestStream = 103 };

double wrap(double x, double lower, double width) {
  return lower + std::fmod(std::fmod(x - lower, width) + width, width);
}

// Standard normal by Box-Muller on uniform01: the same numbers on every
// standard library.
double normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng), u2 = uniform01(rng);
  return std::sqrt(-2.0 * det::log(u1)) * det::cos(2.0 * M_PI * u2);
}

Eigen::MatrixXd draw_queries(const JointSpaceProblem& p, const Eigen::MatrixXd& surface, std::size_t count,
                             double near_share, double sigma, std::uint64_t seed, std::uint64_t stream) {
  std::mt19937_64 rng = chunk_generator(seed, stream);
  const Eigen::Index n = p.dimension();
  Eigen::MatrixXd q(n, static_cast<Eigen::Index>(count));
  // Near and uniform rows interleave, so that every prefix of the set (a
  // model that trains on the first N rows) has the same mix.
  auto is_near = [near_share](std::size_t k) {
    return std::floor(near_share * static_cast<double>(k + 1)) > std::floor(near_share * static_cast<double>(k));
  };
  for (std::size_t k = 0; k < count; ++k) {
    const auto col = static_cast<Eigen::Index>(k);
    if (is_near(k)) {
      const auto s = static_cast<Eigen::Index>(uniform01(rng) * static_cast<double>(surface.cols()));
      for (Eigen::Index i = 0; i < n; ++i) {
        const double x = surface(i, s) + sigma * normal(rng);
        q(i, col) = p.periodic[static_cast<std::size_t>(i)] ? wrap(x, p.lower[i], p.upper[i] - p.lower[i])
                                                            : std::clamp(x, p.lower[i], p.upper[i]);
      }
    } else {
      for (Eigen::Index i = 0; i < n; ++i) q(i, col) = p.lower[i] + (p.upper[i] - p.lower[i]) * uniform01(rng);
    }
  }
  return q;
}

NpyArray set_to_array(const DistanceSet& s) {
  const Eigen::Index n = s.dimension();
  NpyArray a(s.size(), 1 + 3 * n);
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    a.block(k, 0, 1, n) = s.q.col(k).transpose();
    a(k, n) = s.d[k];
    a.block(k, n + 1, 1, n) = s.witness.col(k).transpose();
    a.block(k, 2 * n + 1, 1, n) = s.gradient(k).transpose();
  }
  return a;
}

DistanceSet array_to_set(const NpyArray& a, Eigen::Index n, const std::string& what) {
  if (a.cols() != 1 + 3 * n)
    throw InputError(what + ": " + std::to_string(a.cols()) + " columns, expected " + std::to_string(1 + 3 * n));
  DistanceSet s;
  s.q = a.leftCols(n).transpose();
  s.d = a.col(n);
  s.witness = a.block(0, n + 1, a.rows(), n).transpose();
  if (!s.q.allFinite() || !s.d.allFinite() || !s.witness.allFinite()) throw InputError(what + ": non-finite values");
  return s;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

DatasetOptions resolved(const DatasetOptions& o, int n) {
  DatasetOptions r = o;
  if (r.surface_points == 0) r.surface_points = n <= 2 ? 10000 : 50000;
  if (r.train == 0) r.train = n <= 2 ? 20000 : 60000;
  if (r.validation == 0) r.validation = n <= 2 ? 200000 : 400000;
  if (r.grid_resolution == 0) r.grid_resolution = n == 1 ? 4096 : n == 2 ? 256 : n == 3 ? 64 : 24;
  if (r.test == 0) throw InputError("--test: the test set cannot be empty");
  if (!(r.near_share >= 0 && r.near_share <= 1)) throw InputError("near_share must be in [0, 1]");
  if (!(r.near_sigma > 0)) throw InputError("near_sigma must be positive");
  if (r.grid_resolution < 2) throw InputError("--grid: at least 2 nodes per joint");
  return r;
}

DistanceSet label_distances(CollisionLabeler& labeler, const SurfaceDistance& surface, Eigen::MatrixXd q,
                            unsigned threads, const LabelProgress& progress) {
  const std::vector<std::uint8_t> colliding = labeler(q, progress);
  DistanceSet s;
  s.d.resize(q.cols());
  s.witness.resize(q.rows(), q.cols());
  const auto total = static_cast<std::size_t>(q.cols());
  const unsigned t = thread_count(threads, std::max<std::size_t>(total / 4096, 1));
  std::atomic<std::size_t> next{0};
  run_parallel(
      t,
      [&](unsigned) {
        constexpr std::size_t kChunk = 4096;
        for (std::size_t begin = next.fetch_add(kChunk); begin < total; begin = next.fetch_add(kChunk))
          for (std::size_t k = begin; k < std::min(total, begin + kChunk); ++k) {
            const auto c = static_cast<Eigen::Index>(k);
            Eigen::Index w = 0;
            const double d = surface.nearest(q.col(c).data(), &w);
            s.d[c] = colliding[k] ? -d : d;
            s.witness.col(c) = surface.points().col(w);
          }
      },
      [] {});
  s.q = std::move(q);
  return s;
}

JointSpaceDataset build_dataset(const Robot& robot, const JointSpaceProblem& problem, const DatasetOptions& options,
                                const DatasetProgress& progress) {
  JointSpaceDataset ds;
  ds.problem = problem;
  ds.options = resolved(options, problem.dimension());
  const DatasetOptions& o = ds.options;
  const Eigen::Index n = problem.dimension();

  auto t0 = Clock::now();
  SurfaceSamplingOptions so;
  so.points = o.surface_points;
  so.seed = o.seed;
  so.tolerance = o.tolerance;
  so.threads = o.threads;
  const SurfaceSamples samples =
      sample_surface(robot, problem.a(), problem.b(), problem.joints, problem.reference, so,
                     [&](std::size_t done, std::size_t total) {
                       if (progress) progress("surface", done, total);
                     });
  ds.surface = samples.points;
  ds.images = samples.images;
  ds.collision_checks = samples.collision_checks;
  ds.seconds_sampling = seconds_since(t0);

  Eigen::MatrixXd all(n, ds.surface.cols() + ds.images.cols());
  all << ds.surface, ds.images;
  const SurfaceDistance surface(all);
  {
    std::vector<double> spacing(static_cast<std::size_t>(ds.surface.cols()));
    for (Eigen::Index k = 0; k < ds.surface.cols(); ++k) spacing[static_cast<std::size_t>(k)] = surface.spacing(k);
    std::sort(spacing.begin(), spacing.end());
    if (!spacing.empty()) {
      ds.surface_spacing_median = spacing[spacing.size() / 2];
      ds.surface_spacing_max = spacing.back();
    }
  }

  t0 = Clock::now();
  CollisionLabeler labeler(robot, problem, o.threads);
  auto stage = [&](const std::string& name) {
    return [&progress, name](std::size_t done, std::size_t total) {
      if (progress) progress(name, done, total);
    };
  };
  ds.train = label_distances(labeler, surface,
                             draw_queries(problem, ds.surface, o.train, o.near_share, o.near_sigma, o.seed, kTrainStream),
                             o.threads, stage("train"));
  ds.validation = label_distances(
      labeler, surface,
      draw_queries(problem, ds.surface, o.validation, o.near_share, o.near_sigma, o.seed, kValidationStream), o.threads,
      stage("validation"));
  ds.test = label_distances(labeler, surface,
                            draw_queries(problem, ds.surface, o.test, 0.0, o.near_sigma, o.seed, kTestStream),
                            o.threads, stage("test"));

  ds.grid.lower = problem.lower;
  ds.grid.upper = problem.upper;
  ds.grid.resolution = Eigen::VectorXi::Constant(n, o.grid_resolution);
  Eigen::Index nodes = 1;
  for (Eigen::Index i = 0; i < n; ++i) nodes *= o.grid_resolution;
  Eigen::MatrixXd grid_q(n, nodes);
  for (Eigen::Index k = 0; k < nodes; ++k) grid_q.col(k) = ds.grid.node(k);
  ds.grid.values = label_distances(labeler, surface, grid_q, o.threads, stage("grid")).d;
  ds.collision_checks += static_cast<std::uint64_t>(o.train + o.validation + o.test) + static_cast<std::uint64_t>(nodes);
  ds.seconds_labelling = seconds_since(t0);
  return ds;
}

nlohmann::json dataset_metadata(const JointSpaceDataset& ds) {
  const JointSpaceProblem& p = ds.problem;
  const DatasetOptions& o = ds.options;
  nlohmann::json j;
  j["format"] = "hycol-joint-space-dataset";
  j["format_version"] = 1;
  j["tool_version"] = HYCOL_VERSION;
  j["robot"] = p.robot;
  j["pair"] = p.pair;
  j["joints"] = p.joint_names;
  j["lower"] = vector_json(p.lower);
  j["upper"] = vector_json(p.upper);
  j["periodic"] = p.periodic;
  j["reference"] = vector_json(p.reference);
  j["seed"] = o.seed;
  j["tolerance"] = o.tolerance;
  j["near_share"] = o.near_share;
  j["near_sigma"] = o.near_sigma;
  j["surface_points"] = ds.surface.cols();
  j["surface_images"] = ds.images.cols();
  j["surface_spacing_median"] = ds.surface_spacing_median;
  j["surface_spacing_max"] = ds.surface_spacing_max;
  j["train"] = ds.train.size();
  j["validation"] = ds.validation.size();
  j["test"] = ds.test.size();
  j["grid_resolution"] = std::vector<int>(ds.grid.resolution.data(), ds.grid.resolution.data() + ds.grid.resolution.size());
  j["collision_checks"] = ds.collision_checks;
  const Eigen::Index n = p.dimension();
  std::vector<std::string> columns;
  for (const char* prefix : {"q", "d", "w", "g"}) {
    if (std::string(prefix) == "d") {
      columns.push_back("d");
      continue;
    }
    for (Eigen::Index i = 0; i < n; ++i) columns.push_back(std::string(prefix) + ":" + p.joint_names[static_cast<std::size_t>(i)]);
  }
  j["files"] = {{"surface.npy", "surface_points + surface_images rows of q_R (points on S first, then their 2pi images)"},
                {"train.npy", columns},
                {"validation.npy", columns},
                {"test.npy", columns},
                {"grid.npy", "one row per grid node, joint 0 fastest: q_R then d"}};
  return j;
}

void save_dataset(const std::string& dir, const JointSpaceDataset& ds) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(dir + ": cannot create the folder: " + ec.message());
  const Eigen::Index n = ds.problem.dimension();
  NpyArray surface(ds.surface.cols() + ds.images.cols(), n);
  surface.topRows(ds.surface.cols()) = ds.surface.transpose();
  surface.bottomRows(ds.images.cols()) = ds.images.transpose();
  write_npy(dir + "/surface.npy", surface);
  write_npy(dir + "/train.npy", set_to_array(ds.train));
  write_npy(dir + "/validation.npy", set_to_array(ds.validation));
  write_npy(dir + "/test.npy", set_to_array(ds.test));
  NpyArray grid(ds.grid.values.size(), n + 1);
  for (Eigen::Index k = 0; k < ds.grid.values.size(); ++k) {
    grid.block(k, 0, 1, n) = ds.grid.node(k).transpose();
    grid(k, n) = ds.grid.values[k];
  }
  write_npy(dir + "/grid.npy", grid);
  // Run facts apart, so that dataset.json is the same bytes on every machine.
  const nlohmann::json timings{{"seconds_sampling", ds.seconds_sampling}, {"seconds_labelling", ds.seconds_labelling}};
  write_file_atomically(dir + "/timings.json", timings.dump(2) + "\n");
  // Last: a folder with dataset.json is complete.
  write_file_atomically(dir + "/dataset.json", dataset_metadata(ds).dump(2) + "\n");
}

JointSpaceDataset load_dataset(const std::string& dir, const Robot& robot) {
  const std::string meta_path = dir + "/dataset.json";
  std::ifstream in(meta_path);
  if (!in) throw InputError(meta_path + ": cannot open (run `hycol sample` first)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(meta_path + ": " + e.what());
  }
  JointSpaceDataset ds;
  try {
    if (j.at("format").get<std::string>() != "hycol-joint-space-dataset" || j.at("format_version").get<int>() != 1)
      throw InputError(meta_path + ": format: not a version-1 hycol joint-space dataset");
    ds.problem = joint_space_problem(robot, j.at("pair").get<std::string>());
    if (j.at("joints").get<std::vector<std::string>>() != ds.problem.joint_names)
      throw InputError(meta_path + ": joints: do not match the robot's joints between the pair's bodies");
    const auto lower = j.at("lower").get<std::vector<double>>(), upper = j.at("upper").get<std::vector<double>>();
    for (Eigen::Index i = 0; i < ds.problem.dimension(); ++i)
      if (lower.size() != static_cast<std::size_t>(ds.problem.dimension()) ||
          upper.size() != lower.size() || lower[static_cast<std::size_t>(i)] != ds.problem.lower[i] ||
          upper[static_cast<std::size_t>(i)] != ds.problem.upper[i])
        throw InputError(meta_path + ": lower/upper: the robot's sampling ranges changed since sampling");
    const auto reference = j.at("reference").get<std::vector<double>>();
    if (reference.size() != static_cast<std::size_t>(ds.problem.reference.size()))
      throw InputError(meta_path + ": reference: wrong size for the robot");
    ds.problem.reference = Eigen::Map<const Eigen::VectorXd>(reference.data(), ds.problem.reference.size());
    ds.options.seed = j.at("seed").get<std::uint64_t>();
    ds.options.tolerance = j.at("tolerance").get<double>();
    ds.options.near_share = j.at("near_share").get<double>();
    ds.options.near_sigma = j.at("near_sigma").get<double>();
    ds.surface_spacing_median = j.at("surface_spacing_median").get<double>();
    ds.surface_spacing_max = j.at("surface_spacing_max").get<double>();
    ds.collision_checks = j.at("collision_checks").get<std::uint64_t>();
    // timings.json is informative only: a dataset copied without it still loads.
    if (std::ifstream t(dir + "/timings.json"); t) {
      const nlohmann::json timings = nlohmann::json::parse(t, nullptr, false);
      if (timings.is_object()) {
        ds.seconds_sampling = timings.value("seconds_sampling", 0.0);
        ds.seconds_labelling = timings.value("seconds_labelling", 0.0);
      }
    }
    const auto resolution = j.at("grid_resolution").get<std::vector<int>>();
    const Eigen::Index n = ds.problem.dimension();
    if (resolution.size() != static_cast<std::size_t>(n)) throw InputError(meta_path + ": grid_resolution: wrong size");
    const NpyArray surface = read_npy(dir + "/surface.npy");
    const auto points = j.at("surface_points").get<Eigen::Index>();
    if (surface.cols() != n || points > surface.rows() || points <= 0)
      throw InputError(dir + "/surface.npy: shape does not match dataset.json");
    ds.surface = surface.topRows(points).transpose();
    ds.images = surface.bottomRows(surface.rows() - points).transpose();
    ds.train = array_to_set(read_npy(dir + "/train.npy"), n, dir + "/train.npy");
    ds.validation = array_to_set(read_npy(dir + "/validation.npy"), n, dir + "/validation.npy");
    ds.test = array_to_set(read_npy(dir + "/test.npy"), n, dir + "/test.npy");
    ds.options.surface_points = static_cast<std::size_t>(points);
    ds.options.train = static_cast<std::size_t>(ds.train.size());
    ds.options.validation = static_cast<std::size_t>(ds.validation.size());
    ds.options.test = static_cast<std::size_t>(ds.test.size());
    ds.options.grid_resolution = resolution[0];
    const NpyArray grid = read_npy(dir + "/grid.npy");
    ds.grid.lower = ds.problem.lower;
    ds.grid.upper = ds.problem.upper;
    ds.grid.resolution = Eigen::Map<const Eigen::VectorXi>(resolution.data(), n);
    Eigen::Index nodes = 1;
    for (int r : resolution) nodes *= r;
    if (grid.rows() != nodes || grid.cols() != n + 1) throw InputError(dir + "/grid.npy: shape does not match grid_resolution");
    ds.grid.values = grid.col(n);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(meta_path + ": " + e.what());
  }
  return ds;
}

}  // namespace hycol
