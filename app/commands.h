#pragma once
// Each subcommand of hrad registers itself on the top-level CLI11 app.

#include <CLI/CLI.hpp>

namespace hrad {

void add_info_command(CLI::App& app);
void add_solve_command(CLI::App& app);

}  // namespace hrad
