#pragma once
// Each subcommand of hrad registers itself on the top-level CLI11 app.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "io/mgf_reader.h"
#include "solver/scene.h"

namespace hrad {

// The options of every command that reads a scene.
inline void add_scene_options(CLI::App* cmd, MgfOptions& mgf) {
  cmd->add_option("--curve-divisions", mgf.curve_divisions,
                  "MGF: polygons per quarter circle of sph, cyl, cone, ring and torus (RenderPark's default)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
}

// The options of every command that meshes a scene (the path-traced reference does not).
inline void add_scene_options(CLI::App* cmd, MgfOptions& mgf, SceneBuildOptions& build) {
  add_scene_options(cmd, mgf);
  cmd->add_flag(
      "--no-contacts", [&build](std::int64_t) { build.contacts.cut = false; },
      "Do not cut patches where other geometry touches them, nor drop the parts no light reaches");
  cmd->add_option("--contact-tolerance", build.contacts.tolerance,
                  "Gaps up to this wide (scene units) are contacts (default: 1e-3 of the scene's diagonal)")
      ->check(CLI::NonNegativeNumber);
}

// On stderr: how many faces were dropped, and where and why (the first max_dropped_listed).
void warn_of_dropped_faces(const Scene& scene);

void add_info_command(CLI::App& app);
void add_solve_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_reference_commands(CLI::App& app);  // reference, error
void add_bench_command(CLI::App& app);

}  // namespace hrad
