#include "vis/display.h"

#include <X11/Xlib.h>

#include <cstdlib>

namespace hrad {

std::optional<std::string> display_problem() {
  const char* name = std::getenv("DISPLAY");
  const std::string hint =
      "offscreen rendering needs an X server: run the command under `xvfb-run -a` "
      "(Debian packages xvfb and xauth; scripts/setup.sh installs them)";
  if (!name || !*name) return "no DISPLAY is set; " + hint;
  // Opening the display here turns VTK's abort on a missing server into a clear message.
  Display* display = XOpenDisplay(name);
  if (!display) return "cannot open X display '" + std::string(name) + "'; " + hint;
  XCloseDisplay(display);
  return std::nullopt;
}

}  // namespace hrad
