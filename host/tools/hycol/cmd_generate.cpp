// hycol generate ROBOT -o DIR [--models DIR] [--pairs FILE]
// Writes the robot's hybrid collision model as C sources for the firmware
// (docs/generate.md): DIR/hycol_model_<name>.h, <name>_info.c, <name>_f32.c,
// <name>_q.c, and with a can: section the gateway's configuration
// hycol_gateway_<name>.h, <name>_gateway.c. Every check runs before the first byte is written; the four
// files are then written beside their targets and only renamed over them
// once all are complete, so an error leaves DIR as it was.
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_common.hpp"
#include "hycol/atomic_file.hpp"
#include "hycol/c_table_writer.hpp"
#include "hycol/error.hpp"
#include "hycol/safety_model.hpp"

namespace hycol::cli {

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

std::string percent(const nlohmann::json& v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", v.get<double>());
  return b;
}

// The per-pair table: class, model, offset, lost range and false negatives of
// every modelled pair, from pairs.json (capsule pairs: the triage's samples)
// and the model files (joint-space pairs: their held-out test set; mirrors
// use their source's network and offset, checked by `hycol mirror`).
void print_pair_table(const SafetyModelDescription& d) {
  const nlohmann::json pairs = read_json(d.pairs_path);
  std::map<std::string, nlohmann::json> by_name;
  std::map<std::string, int> class_count;
  for (const auto& p : pairs.at("pairs")) {
    by_name[p.at("name").get<std::string>()] = p;
    ++class_count[p.at("class").get<std::string>()];
  }
  std::printf("%-28s %-12s %-34s %-12s %-11s %s\n", "pair", "class", "model", "offset", "lost range",
              "false negatives");
  // Lost range: on the triage's samples (capsules), the model file's test set at the file's own offset
  // (networks; ">" when the tables' offset is larger, see docs/generate.md).
  for (const SafetyCapsulePair& cp : d.capsule_pairs) {
    const nlohmann::json& p = by_name.at(cp.name);
    char model[64];
    std::snprintf(model, sizeof model, "capsules r %.1f + %.1f mm",
                  1e3 * d.capsules[static_cast<std::size_t>(cp.capsule_a)].capsule.radius,
                  1e3 * d.capsules[static_cast<std::size_t>(cp.capsule_b)].capsule.radius);
    const std::string fn = std::to_string(p.at("capsule_false_negatives").get<long>()) + " of " +
                           std::to_string(p.at("collisions").get<long>()) + " collisions";
    std::printf("%-28s %-12s %-34s %-12s %-11s %s\n", cp.name.c_str(), "capsule", model, "(contains)",
                percent(100.0 * p.at("capsule_false_positive_rate").get<double>()).c_str(), fn.c_str());
  }
  for (const SafetyJointSpacePair& jp : d.joint_space_pairs) {
    const SafetyNetwork& net = d.networks[static_cast<std::size_t>(jp.network)];
    std::string model = "mlp";
    for (std::size_t l = 0; l < net.layers.size(); ++l) model += (l ? "," : " ") + std::to_string(net.layers[l]);
    char offset[32];
    std::snprintf(offset, sizeof offset, "%.4g rad", jp.offset);
    std::string lost = "", fn = "";
    const bool certified = jp.offset_kind == "certified";
    if (jp.offset_kind != d.offset_kind) std::snprintf(offset, sizeof offset, "%.4g rad (%s)", jp.offset, jp.offset_kind.c_str());
    // A model file's figures at its own offset; ">" when the tables' is
    // larger (a mirror's check asked for more): the figure is a lower bound.
    auto figures = [&](const std::string& file, const char* tests) {
      const nlohmann::json m = read_json(file);
      lost = percent(m.at(certified ? "lost_range_pct_certified" : "lost_range_pct"));
      if (jp.offset > m.at(certified ? "offset_certified" : "offset_empirical").get<double>()) lost = ">" + lost;
      fn = std::to_string(m.at(certified ? "false_negatives_certified" : "false_negatives").get<long>()) + " of " +
           std::to_string(m.at("test_size").get<long>()) + tests;
    };
    if (jp.mirror_of.empty()) {
      figures(net.file, " tests");
    } else {
      std::string signs;
      for (const int s : jp.signs) signs += s > 0 ? "+" : "-";
      model += " = " + jp.mirror_of.substr(0, jp.mirror_of.find('_')) + " (" + signs + ")";
      if (jp.mirror_check.empty()) {
        lost = "as source";
        fn = "mirror: checked by hycol mirror";
      } else {
        figures(jp.mirror_check, " own tests");
      }
    }
    std::printf("%-28s %-12s %-34s %-12s %-11s %s\n", jp.name.c_str(), "joint_space", model.c_str(), offset,
                lost.c_str(), fn.c_str());
  }
  std::string others;
  for (const auto& [c, n] : class_count)
    if (c != "capsule" && c != "joint_space") others += (others.empty() ? "" : ", ") + c + " " + std::to_string(n);
  const std::size_t disabled = pairs.contains("disabled") && pairs.at("disabled").is_array() ? pairs.at("disabled").size() : 0;
  std::string empirical;
  for (const SafetyJointSpacePair& jp : d.joint_space_pairs)
    if (jp.offset_kind != d.offset_kind) empirical += (empirical.empty() ? "" : ", ") + jp.name;
  const std::string other_kind = d.offset_kind == "certified" ? "empirical" : "certified";
  std::printf("not modelled: %s%s%zu disabled (SRDF / ignore_pairs); offsets: %s%s%s\n", others.c_str(),
              others.empty() ? "" : ", ", disabled, d.offset_kind.c_str(),
              empirical.empty() ? "" : (", " + other_kind + " for ").c_str(), empirical.c_str());
}

}  // namespace

Command register_generate(CLI::App& app) {
  auto* cmd = app.add_subcommand("generate", "Write the firmware's C tables of the hybrid collision model (float and fixed point)");
  struct Args {
    RobotArgs robot;
    std::string dir, models, pairs;
    bool table = false;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  cmd->add_option("-o,--output", args->dir, "Folder of the generated sources (created)")->required();
  cmd->add_option("--models", args->models,
                  "Folder of the trained joint-space networks (default: the config's `models`, else models/ beside it)");
  cmd->add_option("--pairs", args->pairs, "The triage's pairs file (default: pairs.json beside the config)");
  cmd->add_flag("--table", args->table,
                "Also print the per-pair table: class, model, offset, lost range, false negatives");
  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    const Robot robot = load(args->robot);
    const SafetyModelDescription d = describe_safety_model(robot, args->models, args->pairs);
    const GeneratedSources sources = generate_c_sources(d);
    std::error_code ec;
    std::filesystem::create_directories(args->dir, ec);
    if (ec || !std::filesystem::is_directory(args->dir))
      throw RuntimeFailure(args->dir + ": cannot create the output folder" + (ec ? ": " + ec.message() : ""));
    std::vector<std::pair<std::string, std::string>> files;
    for (const auto& [name, content] : sources.files) files.emplace_back(args->dir + "/" + name, content);
    write_files_atomically(files);
    // Without a can: section, a gateway configuration left from an earlier
    // run would carry another hash: the firmware would refuse it at BOOT.
    std::string removed;
    if (!d.can)
      for (const std::string& stale : {"hycol_gateway_" + d.name + ".h", d.name + "_gateway.c"})
        if (std::filesystem::remove(args->dir + "/" + stale, ec)) removed += (removed.empty() ? "" : ", ") + stale;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %zu joints, %zu frames, %zu capsules, %zu capsule pairs, %zu joint-space pairs on %zu network(s)\n",
                d.name.c_str(), d.joint_names.size(), d.frames.size(), d.capsules.size(), d.capsule_pairs.size(),
                d.joint_space_pairs.size(), d.networks.size());
    std::printf("  content hash %s, crc32_f32 0x%08X, crc32_q 0x%08X\n", d.content_hash.c_str(),
                static_cast<unsigned>(sources.crc32_f32), static_cast<unsigned>(sources.crc32_q));
    std::string written;
    for (const auto& f : sources.files) written += (written.empty() ? "" : ", ") + f.first;
    std::printf("wrote %s/{%s} in %.2f s\n", args->dir.c_str(), written.c_str(), seconds);
    if (!removed.empty())
      std::printf("removed %s/{%s}: no can: section, no gateway configuration\n", args->dir.c_str(), removed.c_str());
    for (const SafetyModelChoice& c : d.model_choices)
      std::printf("  %s: capsules lose %s, the network%s (%s offset) %s: %s\n", c.pair.c_str(),
                  percent(c.capsule_lost_pct).c_str(), c.network_pair == c.pair ? "" : (" of " + c.network_pair).c_str(),
                  c.offset_kind.c_str(), percent(c.network_lost_pct).c_str(), c.joint_space ? "network" : "capsules");
    if (args->table) print_pair_table(d);
    return 0;
  };
}

}  // namespace hycol::cli
