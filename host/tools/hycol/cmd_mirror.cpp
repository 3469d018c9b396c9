// hycol mirror ROBOT --pair NAME --from SOURCE_DIR --model SPEC -o DIR
// Derives a pair's MLP from a mirror-image pair's (robot config: joint_space:
// PAIR: {mirror_of: OTHER, signs: [...]}) instead of training it again, then
// checks it against the pair's own samples: its own dataset in DIR (sampled
// when missing), metrics.json as for `hycol train`, plus how the source's
// offset fares on it.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hycol/conservative_offset.hpp"
#include "hycol/error.hpp"
#include "hycol/mlp.hpp"
#include "model_report.hpp"
#include "sample_options.hpp"

namespace hycol::cli {
namespace {

using nlohmann::json;

// q_R(target) = signs ⊙ q_R(source): d̂_t(q) = d̂_s(signs ⊙ q). With s = ±1,
// cos(s q) = cos q and sin(s q) = s sin q, so only the first layer's sine
// columns change sign: the mirrored model is an MLP of the same shape.
Mlp mirrored(const Mlp& source, const std::vector<double>& signs) {
  const int n = source.dimension();
  Eigen::VectorXd p = source.parameters();
  const int in = source.layers()[0], out = source.layers()[1];
  for (int o = 0; o < out; ++o)
    for (int i = 0; i < n; ++i)
      p[static_cast<Eigen::Index>(source.weight_offset(0)) + o * in + n + i] *= signs[static_cast<std::size_t>(i)];
  return Mlp(source.layers(), p);
}

}  // namespace

Command register_mirror(CLI::App& app) {
  auto* cmd = app.add_subcommand("mirror", "Derive a pair's model from its mirror image's (config joint_space.mirror_of)");
  struct Args {
    RobotArgs robot;
    std::string pair, from, dir, model;
    DatasetOptions dataset;
    bool no_plots = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  cmd->add_option("--pair", args->pair, "The pair to derive, BODY_A|BODY_B")->required();
  cmd->add_option("--from", args->from, "Folder of the source pair's `hycol train` run")->required();
  cmd->add_option("--model", args->model, "MLP layer sizes of the source model, e.g. 4,10,10,1")->required();
  cmd->add_option("-o,--output", args->dir, "The pair's own dataset folder: read, or sampled first")->required();
  add_sample_options(*cmd, args->dataset);
  cmd->add_flag("--no-plots", args->no_plots, "2-joint pairs: do not write the Fig. 5 pictures");
  return [args]() {
    const Robot robot = load(args->robot);
    const JointSpaceProblem problem = joint_space_problem(robot, args->pair);
    const std::string config = robot.config.path.empty() ? robot.urdf_path : robot.config.path;
    const RobotConfig::JointSpaceEntry* entry = nullptr;
    for (const auto& [name, m] : robot.config.joint_space)
      if (m.is_mirror() && joint_space_problem(robot, name).pair == problem.pair) entry = &m;
    if (!entry) throw InputError(config + ": joint_space." + problem.pair + ": no mirror_of entry for this pair");
    const std::string at = config + ":" + std::to_string(entry->line) + ": joint_space." + problem.pair;
    const JointSpaceProblem source = joint_space_problem(robot, entry->source);
    if (source.dimension() != problem.dimension() || entry->signs.size() != problem.joints.size())
      throw InputError(at + ".signs: " + std::to_string(entry->signs.size()) + " signs for " +
                       std::to_string(problem.joints.size()) + " joints (source " + source.pair + " has " +
                       std::to_string(source.joints.size()) + ")");
    const std::vector<int> layers = parse_mlp_layers(args->model, problem.dimension());
    std::string tag = "mlp-" + args->model;
    for (char& c : tag)
      if (c == ',') c = '-';
    const std::string model_path = args->from + "/" + tag + ".json";
    std::ifstream in(model_path);
    if (!in) throw InputError(model_path + ": cannot open (train the source pair first)");
    json saved;
    try {
      saved = json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(model_path + ": " + e.what());
    }
    if (saved.value("pair", "") != source.pair)
      throw InputError(model_path + ": pair: holds " + saved.value("pair", std::string("?")) + ", not the source " +
                       source.pair);
    Mlp source_model(layers, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(mlp_parameter_count(layers))));
    try {
      const auto p = saved.at("model_data").at("parameters").get<std::vector<double>>();
      source_model = Mlp(layers, Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size())));
    } catch (const json::exception& e) {
      throw InputError(model_path + ": model_data.parameters: " + e.what());
    }
    const Mlp model = mirrored(source_model, entry->signs);

    double sample_seconds = 0;
    const JointSpaceDataset ds = dataset_in(robot, problem, args->dir, args->dataset, false, &sample_seconds);
    const double source_offset = saved.value("offset_empirical", 0.0);
    const double source_certified = saved.value("offset_certified", 0.0);
    const Classification with_source = classify(model, ds.test, source_offset, args->dataset.threads);
    const Classification with_source_certified = classify(model, ds.test, source_certified, args->dataset.threads);
    ReportOptions report;
    report.dir = args->dir;
    report.threads = args->dataset.threads;
    report.plots = !args->no_plots;
    report.sample_seconds = sample_seconds;
    report.training = {{"mirror_of", source.pair}, {"from", model_path}};
    report.extra = {{"mirror_of", source.pair},
                    {"signs", entry->signs},
                    {"source_offset_empirical", source_offset},
                    {"false_negatives_source_offset", with_source.false_negatives},
                    {"lost_range_pct_source_offset", with_source.lost_range_pct()},
                    {"source_offset_certified", source_certified},
                    {"false_negatives_source_certified", with_source_certified.false_negatives}};
    evaluate_and_write(robot, ds, model, report);
    std::printf("  with %s's offsets: empirical %.4f rad -> %llu false negatives, %.3f%% lost; certified %.4f rad -> %llu false negatives\n",
                source.pair.c_str(), source_offset, static_cast<unsigned long long>(with_source.false_negatives),
                with_source.lost_range_pct(), source_certified,
                static_cast<unsigned long long>(with_source_certified.false_negatives));
    return 0;
  };
}

}  // namespace hycol::cli
