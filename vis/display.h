#pragma once
// Debian's VTK renders only through X (no OSMesa, no EGL), so every offscreen figure needs an
// X server: a real one, or Xvfb started by `xvfb-run -a`.

#include <optional>
#include <string>

namespace hrad {

// Why no X display can be opened, with what to do about it; nullopt when one can.
std::optional<std::string> display_problem();

}  // namespace hrad
