// isopart: one executable, thin dispatch into the subcommands.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>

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
