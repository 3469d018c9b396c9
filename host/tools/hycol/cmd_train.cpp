// hycol train ROBOT --pair NAME --model SPEC -o DIR
// Fits a joint-space distance model on DIR's dataset (sampling it first when
// DIR has none), makes it conservative and writes DIR/metrics.json.
//
//   SPEC: "4,20,1" (MLP layer sizes), "fourier:K" (K largest Fourier
//   coefficients of d_S on the grid), "svm" (Gaussian-kernel SVR).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hycol/atomic_file.hpp"
#include "hycol/conservative_offset.hpp"
#include "hycol/distance_dataset.hpp"
#include "hycol/error.hpp"
#include "hycol/field_plots.hpp"
#include "hycol/fourier_model.hpp"
#include "hycol/mlp_training.hpp"
#include "hycol/svm_model.hpp"
#include "model_report.hpp"
#include "sample_options.hpp"

namespace hycol::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kBand = 0.3;  // rad: the band around S where accuracy is also reported

// "4,20,1" -> "mlp-4-20-1", "fourier:112" -> "fourier-112": file-name safe.
std::string model_tag(const DistanceModel& m) {
  std::string s = m.kind() == "mlp" ? "mlp-" + m.spec() : m.spec();
  for (char& c : s)
    if (c == ',' || c == ':') c = '-';
  return s;
}

json model_json(const DistanceModel& m) {
  json j{{"kind", m.kind()}, {"spec", m.spec()}, {"size", m.size()}, {"size_unit", m.size_unit()}};
  if (const auto* mlp = dynamic_cast<const Mlp*>(&m)) {
    j["layers"] = mlp->layers();
    j["activation"] = "tanh";
    j["input"] = "[cos q, sin q]";
    j["parameters"] = std::vector<double>(mlp->parameters().data(), mlp->parameters().data() + mlp->parameters().size());
  } else if (const auto* f = dynamic_cast<const FourierModel*>(&m)) {
    json terms = json::array();
    for (const FourierTerm& t : f->terms())
      terms.push_back({{"frequency", std::vector<int>(t.frequency.begin(), t.frequency.begin() + f->dimension())},
                       {"cos", t.cos_amplitude},
                       {"sin", t.sin_amplitude}});
    j["terms"] = terms;
  } else if (const auto* s = dynamic_cast<const SvmModel*>(&m)) {
    j["gamma"] = s->gamma();
    j["rho"] = s->rho();
  }
  return j;
}

// Mean host time of one evaluation with its gradient, over the test set.
double evaluation_ns(const DistanceModel& m, const DistanceSet& test) {
  const Eigen::Index count = std::min<Eigen::Index>(test.size(), 200000);
  double grad[4], sink = 0;
  const auto t0 = Clock::now();
  for (Eigen::Index k = 0; k < count; ++k) sink += m.evaluate(test.q.col(k).data(), grad) + grad[0];
  const double ns = 1e9 * since(t0) / static_cast<double>(std::max<Eigen::Index>(count, 1));
  volatile double keep = sink;  // the loop must not be optimised away
  (void)keep;
  return ns;
}

}  // namespace

json evaluate_and_write(const Robot& robot, const JointSpaceDataset& ds, const DistanceModel& model,
                        const ReportOptions& r) {
  const unsigned threads = r.threads;
  const JointSpaceProblem& problem = ds.problem;
  const OffsetMetrics m = offset_metrics(model, ds.validation, ds.test, threads);
  Eigen::MatrixXd all(problem.dimension(), ds.surface.cols() + ds.images.cols());
  all << ds.surface, ds.images;
  const SurfaceDistance surface(all);
  CertificateOptions certificate = r.certificate;
  certificate.threads = threads;
  // d_S to points overestimates the distance to S by up to half the spacing.
  certificate.coverage_margin = ds.surface_spacing_max / 2;
  const auto t_cert = Clock::now();
  const auto* mlp = dynamic_cast<const Mlp*>(&model);
  CollisionLabeler labeler(robot, ds.problem, threads);
  const Certificate cert = certify_offset(model, labeler, ds.problem, surface, ds.grid,
                                          mlp ? mlp->lipschitz_global() : 0.0, certificate);
  const double certify_seconds = since(t_cert);
  const Classification certified = classify(model, ds.test, cert.offset, threads);
  double band_squared = 0;
  std::size_t band = 0;
  for (Eigen::Index k = 0; k < ds.test.size(); ++k)
    if (std::abs(ds.test.d[k]) < kBand) {
      const double e = model.evaluate(ds.test.q.col(k).data(), nullptr) - ds.test.d[k];
      band_squared += e * e;
      ++band;
    }

  json out;
  out["pair"] = problem.pair;
  if (mlp) out["model"] = mlp->layers();
  else out["model"] = model.spec();
  out["joints"] = problem.joint_names;
  out["rmse"] = m.rmse;
  out["lost_range_pct"] = m.lost_range_pct;
  out["false_negatives"] = m.false_negatives;
  out["test_size"] = m.test_size;
  out["offset_empirical"] = m.offset_empirical;
  out["offset_certified"] = cert.offset;
  out["train_seconds"] = r.train_seconds;
  // Beyond the interface keys:
  out["robot"] = problem.robot;
  out["kind"] = model.kind();
  out["size"] = model.size();
  out["size_unit"] = model.size_unit();
  out["rmse_band"] = band ? std::sqrt(band_squared / static_cast<double>(band)) : 0.0;
  out["band"] = kBand;
  out["test_free"] = m.test_free;
  out["test_colliding"] = m.test_colliding;
  out["offset_test_min"] = m.offset_test_min;
  out["max_abs_error"] = m.max_abs_error;
  out["max_abs_error_near_surface"] = m.max_abs_error_near;
  out["lost_range_pct_certified"] = certified.lost_range_pct();
  out["false_negatives_certified"] = certified.false_negatives;
  out["evaluation_ns"] = evaluation_ns(model, ds.test);
  out["sample_seconds"] = r.sample_seconds;
  out["certify_seconds"] = certify_seconds;
  out["certificate"] = {{"offset", cert.offset},
                        {"lower_bound", cert.lower_bound},
                        {"converged", cert.converged},
                        {"boxes", cert.boxes},
                        {"collision_checks", cert.collision_checks},
                        {"smallest_box_half_width", cert.smallest_box},
                        {"coverage_margin", certificate.coverage_margin},
                        {"lipschitz_formula_offset", cert.lipschitz_formula},
                        {"grid_epsilon", cert.grid_epsilon},
                        {"lipschitz_global", cert.lipschitz_global}};
  out["training"] = r.training;
  out["dataset"] = {{"seed", ds.options.seed},       {"surface_points", ds.surface.cols()},
                    {"train", ds.train.size()},       {"validation", ds.validation.size()},
                    {"grid", ds.grid.values.size()},  {"surface_spacing_max", ds.surface_spacing_max}};
  for (const auto& [key, value] : r.extra.items()) out[key] = value;
  out["tool_version"] = HYCOL_VERSION;

  const std::string tag = model_tag(model);
  // The model file holds what the network and its offsets are made of, the
  // same bytes on every machine; the run facts (times) stay in metrics.json.
  json saved = out;
  for (const char* run_fact : {"train_seconds", "sample_seconds", "certify_seconds", "evaluation_ns"}) saved.erase(run_fact);
  saved["model_data"] = model_json(model);
  write_file_atomically(r.dir + "/" + tag + ".json", saved.dump(2) + "\n");
  std::vector<std::string> pictures;
  if (problem.dimension() == 2 && r.plots) {
    const std::string pdir = r.dir + "/" + tag;
    std::filesystem::create_directories(pdir);
    FieldPlotInput in;
    in.model = &model;
    in.truth = &ds.grid;
    in.test = &ds.test;
    in.offset = m.offset_empirical;
    in.joint_names = problem.joint_names;
    in.title = problem.robot + " " + problem.pair + " " + model.spec();
    pictures = write_field_plots(pdir, in);
  }
  write_file_atomically(r.dir + "/metrics.json", out.dump(2) + "\n");

  std::printf("%s %s: %zu %s, trained in %.1f s\n", problem.pair.c_str(), model.spec().c_str(), model.size(),
              model.size_unit().c_str(), r.train_seconds);
  std::printf("  test RMSE %.4f rad (%.4f within %.1f rad of S; max error %.4f, %.4f within 0.1 rad) on %llu configurations\n",
              m.rmse, out["rmse_band"].get<double>(), kBand, m.max_abs_error, m.max_abs_error_near,
              static_cast<unsigned long long>(m.test_size));
  std::printf("  empirical offset %.4f rad: lost range %.3f%%, %llu false negatives (test minimum %.4f)\n",
              m.offset_empirical, m.lost_range_pct, static_cast<unsigned long long>(m.false_negatives),
              m.offset_test_min);
  std::printf("  certified offset %.4f rad%s: lost range %.3f%%, %llu false negatives (one-shot Lipschitz form %.3f)\n",
              cert.offset, cert.converged ? "" : " (budget spent)", certified.lost_range_pct(),
              static_cast<unsigned long long>(certified.false_negatives), cert.lipschitz_formula);
  std::printf("wrote %s/metrics.json and %s/%s.json%s\n", r.dir.c_str(), r.dir.c_str(), tag.c_str(),
              pictures.empty() ? "" : (" and " + std::to_string(pictures.size()) + " pictures").c_str());
  return out;
}

Command register_train(CLI::App& app) {
  auto* cmd = app.add_subcommand("train", "Fit a joint-space distance model of a pair and make it conservative");
  struct Args {
    RobotArgs robot;
    std::string pair, dir, model;
    DatasetOptions dataset;
    MlpTrainingOptions mlp;
    SvmOptions svm;
    CertificateOptions certificate;
    bool no_plots = false;
    bool resample = false;
    std::uint64_t train_seed = 0;
  };
  auto args = std::make_shared<Args>();
  args->svm.gamma = 10;
  args->svm.max_train = 5000;
  add_robot_args(*cmd, args->robot);
  cmd->add_option("--pair", args->pair, "Body pair BODY_A|BODY_B, as named by `hycol pairs`")->required();
  cmd->add_option("--model", args->model, "4,20,1 (MLP layer sizes) | fourier:K | svm")->required();
  cmd->add_option("-o,--output", args->dir, "Dataset folder: read, or sampled first when it has no dataset.json")
      ->required();
  add_sample_options(*cmd, args->dataset);
  cmd->add_flag("--resample", args->resample, "Sample a new dataset even if the folder has one");
  cmd->add_option("--iterations", args->mlp.max_iterations, "MLP: Levenberg-Marquardt iterations")->capture_default_str();
  cmd->add_option("--restarts", args->mlp.restarts, "MLP: random starts, best on validation kept")->capture_default_str();
  cmd->add_option("--train-seed", args->train_seed, "MLP: seed of the random starts (0: the dataset's --seed)")
      ->capture_default_str();
  cmd->add_option("--cutoff", args->mlp.cutoff,
                  "MLP: beyond this |d_S| (rad) only the side is fitted (0: least squares everywhere)")
      ->capture_default_str();
  cmd->add_option("--max-train", args->mlp.max_train, "MLP: use the first N training rows (0: all)")->capture_default_str();
  cmd->add_option("--svm-c", args->svm.c, "SVM: C")->capture_default_str();
  cmd->add_option("--svm-gamma", args->svm.gamma, "SVM: RBF gamma on [cos q, sin q]")->capture_default_str();
  cmd->add_option("--svm-epsilon", args->svm.epsilon, "SVM: epsilon tube (rad)")->capture_default_str();
  cmd->add_option("--svm-max-train", args->svm.max_train, "SVM: training rows used")->capture_default_str();
  cmd->add_option("--certify-checks", args->certificate.max_collision_checks,
                  "Certified offset: collision checks budget")
      ->capture_default_str();
  cmd->add_flag("--no-plots", args->no_plots, "2-joint pairs: do not write the Fig. 5 pictures");
  return [args]() {
    const Robot robot = load(args->robot);
    const JointSpaceProblem problem = joint_space_problem(robot, args->pair);
    // The model spec is checked before any sampling time is spent.
    const bool is_fourier = args->model.rfind("fourier:", 0) == 0, is_svm = args->model == "svm";
    std::vector<int> layers;
    std::size_t fourier_keep = 0;
    if (is_fourier) {
      const std::string k = args->model.substr(8);
      if (k.empty() || k.find_first_not_of("0123456789") != std::string::npos || std::stoul(k) == 0)
        throw InputError("--model: '" + args->model + "': fourier:K needs a positive integer K");
      fourier_keep = std::stoul(k);
    } else if (!is_svm) {
      layers = parse_mlp_layers(args->model, problem.dimension());
    }

    double sample_seconds = 0;
    const JointSpaceDataset ds = dataset_in(robot, problem, args->dir, args->dataset, args->resample, &sample_seconds);
    ProgressReporter progress;
    const unsigned threads = args->dataset.threads;
    args->mlp.seed = args->train_seed != 0 ? args->train_seed : ds.options.seed;
    args->mlp.threads = threads;

    const auto t_train = Clock::now();
    std::unique_ptr<DistanceModel> model;
    json training;
    if (is_fourier) {
      model = std::make_unique<FourierModel>(fit_fourier(ds.grid, fourier_keep));
    } else if (is_svm) {
      model = std::make_unique<SvmModel>(fit_svm(ds.train, args->svm));
      training = {{"c", args->svm.c}, {"gamma", args->svm.gamma}, {"epsilon", args->svm.epsilon},
                  {"max_train", args->svm.max_train}};
    } else {
      MlpTrainingReport report;
      auto tick = [&](int iteration, double) {
        progress("train", static_cast<std::size_t>(iteration), static_cast<std::size_t>(args->mlp.max_iterations));
      };
      model = std::make_unique<Mlp>(train_mlp(layers, ds.train, ds.validation, args->mlp, &report, tick));
      progress("train", static_cast<std::size_t>(args->mlp.max_iterations), static_cast<std::size_t>(args->mlp.max_iterations));
      training = {{"optimizer", "Levenberg-Marquardt (hycol)"}, {"iterations", report.iterations},
                  {"restarts", args->mlp.restarts}, {"seed", args->mlp.seed}, {"cutoff", args->mlp.cutoff},        {"train_rmse", report.train_rmse},
                  {"validation_rmse", report.validation_rmse}, {"validation_lost_pct", report.validation_lost_pct},
                  {"kept_seed", report.seed}, {"termination", report.termination}};
      json starts = json::array();
      for (const MlpRestartReport& s : report.restarts)
        starts.push_back({{"seed", s.seed}, {"iterations", s.iterations}, {"train_rmse", s.train_rmse},
                          {"validation_rmse", s.validation_rmse}, {"validation_lost_pct", s.validation_lost_pct}});
      training["starts"] = starts;
    }
    const double train_seconds = since(t_train);

    ReportOptions report;
    report.dir = args->dir;
    report.threads = threads;
    report.certificate = args->certificate;
    report.plots = !args->no_plots;
    report.train_seconds = train_seconds;
    report.sample_seconds = sample_seconds;
    report.training = training;
    evaluate_and_write(robot, ds, *model, report);
    return 0;
  };
}

}  // namespace hycol::cli
