#pragma once
// Debian's VTK renders only through X (no OSMesa, no EGL), so every offscreen figure needs an
// X server: a real one, or Xvfb started by `xvfb-run -a`.

#include <optional>
#include <string>
#include <vector>

namespace hrad {

// Why no X display can be opened, with what to do about it; nullopt when one can.
std::optional<std::string> display_problem();

// Makes sure this process can render: returns if an X display opens; otherwise, once, runs the
// same command again under `xvfb-run -a` (never returns if it can); otherwise throws with what
// to install. args is the process's argv.
void ensure_display(const std::vector<std::string>& args);

}  // namespace hrad
