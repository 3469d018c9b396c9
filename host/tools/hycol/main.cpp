// hycol: the host toolchain of the hycol self-collision safety layer.
//
// Exit codes: 0 success, 1 runtime failure, 2 bad usage or bad input.
#include <iostream>

#include "cli_common.hpp"
#include "hycol/error.hpp"

namespace hycol::cli {
Command register_inspect(CLI::App& app);
Command register_fk(CLI::App& app);
Command register_collide(CLI::App& app);
Command register_capsules(CLI::App& app);
Command register_pairs(CLI::App& app);
Command register_sample(CLI::App& app);
Command register_train(CLI::App& app);
Command register_mirror(CLI::App& app);
Command register_generate(CLI::App& app);
Command register_busplan(CLI::App& app);
Command register_validate(CLI::App& app);
}  // namespace hycol::cli

int main(int argc, char** argv) {
  using namespace hycol::cli;
  CLI::App app{"hycol: self-collision safety layer toolchain (robot model, collision models, firmware tables)"};
  app.set_version_flag("--version", std::string("hycol ") + HYCOL_VERSION);
  app.require_subcommand(1, 1);
  std::vector<std::pair<CLI::App*, Command>> commands;
  auto add = [&](Command (*reg)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    Command c = reg(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(c));
  };
  add(&register_inspect);
  add(&register_fk);
  add(&register_collide);
  add(&register_capsules);
  add(&register_pairs);
  add(&register_sample);
  add(&register_train);
  add(&register_mirror);
  add(&register_generate);
  add(&register_busplan);
  add(&register_validate);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "hycol: error: " << e.what() << " (try --help)\n";
    return 2;
  }
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const hycol::InputError& e) {
    std::cerr << "hycol: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hycol: failure: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
