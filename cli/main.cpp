// isopart: one executable, thin dispatch into the subcommands.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <string>
#include <vector>

#include "allocator_policy.hpp"
#include "commands.hpp"
#include "report_format.hpp"

int main(int argc, char** argv) {
  isopart::retain_freed_memory();
  CLI::App app{"isopart: retrieve the stored 3D shapes a partial scan belongs to, and where"};
  app.require_subcommand(1);
  add_match_command(app);
  add_index_command(app);
  add_store_commands(app);
  add_query_command(app);
  add_synth_command(app);
  add_demo_command(app);
  add_bench_command(app);
  app.set_version_flag("--version", std::string("isopart ") + ISOPART_VERSION);
  // A first word that names no command: said so, with the commands, before CLI11's
  // "argument was not expected".
  const std::vector<CLI::App*> subcommands = app.get_subcommands([](CLI::App*) { return true; });
  const auto is_command = [&](const char* word) {
    return std::any_of(subcommands.begin(), subcommands.end(),
                       [&](CLI::App* command) { return command->check_name(word); });
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::string commands;
    for (const CLI::App* command : subcommands)
      commands += (commands.empty() ? "" : ", ") + command->get_name();
    fmt::print(stderr, "isopart: unknown command '{}'; the commands are: {} (isopart --help)\n",
               isopart_cli::printable(argv[1]), commands);
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ExitStatus& status) {
    return status.code;
  } catch (const std::exception& e) {
    fmt::print(stderr, "isopart: {}\n", isopart_cli::printable(e.what()));
    return 1;
  }
  return 0;
}
