#pragma once
// Each subcommand of hrad registers itself on the top-level CLI11 app.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "io/mgf_reader.h"
#include "solver/scene.h"

namespace hrad {

// CLI11's PositiveNumber and NonNegativeNumber state their bounds as doubles ("Value 0 not in
// range 0.000000 to 179769313486231570814527423731704356798070567525844996598917476803157...",
// the first bound being the smallest positive double): these state the rule instead.
inline CLI::Validator number_at_least_zero(bool zero_allowed) {
  return CLI::Validator(
      [zero_allowed](std::string& input) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(input, value) || std::isnan(value)) return input + " is not a number";
        if (value < 0 || (value == 0 && !zero_allowed))
          return input + (zero_allowed ? " is negative: give 0 or more" : " is not positive: give more than 0");
        return {};
      },
      zero_allowed ? "NONNEGATIVE" : "POSITIVE");
}
inline const CLI::Validator positive_number = number_at_least_zero(false);
inline const CLI::Validator non_negative_number = number_at_least_zero(true);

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
      ->check(non_negative_number);
}

// On stderr, where a figure has no camera to take (no <scene>.camera, none asked for): VTK's view
// of the bounds looks from outside them along -z, so an interior such as a hospital ward shows
// its unlit outside, a black picture with no word of why. `ask` says how to give a camera.
void note_view_of_bounds(const std::string& what, const std::string& ask);

// On stderr: how many faces were dropped, and where and why (the first max_dropped_listed).
void warn_of_dropped_faces(const Scene& scene);

void add_info_command(CLI::App& app);
void add_solve_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_reference_commands(CLI::App& app);  // reference, error
void add_bench_command(CLI::App& app);

}  // namespace hrad
