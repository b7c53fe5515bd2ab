// Registration of the isopart subcommands; each lives in its own *_command.cpp.
#pragma once

#include <CLI/CLI.hpp>

// Thrown by a command to end the program with this exit code, after it has said why.
struct ExitStatus {
  int code;
};

void add_match_command(CLI::App& app);
void add_index_command(CLI::App& app);   // index (cli/index_command.cpp)
void add_store_commands(CLI::App& app);  // info, list, check, remove (cli/store_commands.cpp)
void add_synth_command(CLI::App& app);   // synth (cli/synth_command.cpp)
void add_query_command(CLI::App& app);   // query (cli/query_command.cpp)
void add_demo_command(CLI::App& app);    // demo (cli/demo_command.cpp)
void add_bench_command(CLI::App& app);   // bench (cli/bench_command.cpp)
