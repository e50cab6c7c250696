#pragma once
// Each subcommand of hrad registers itself on the top-level CLI11 app.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace hrad {

void add_info_command(CLI::App& app);
void add_solve_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_reference_commands(CLI::App& app);  // reference, error
void add_bench_command(CLI::App& app);

}  // namespace hrad
