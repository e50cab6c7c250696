#include "vis/display.h"

#include <X11/Xlib.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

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

void ensure_display(const std::vector<std::string>& args) {
  const auto problem = display_problem();
  if (!problem) return;
  // The guard stops a loop if Xvfb starts but cannot be opened.
  if (!std::getenv("HRAD_UNDER_XVFB") && std::system("command -v xvfb-run > /dev/null 2>&1") == 0) {
    ::setenv("HRAD_UNDER_XVFB", "1", 1);
    std::vector<std::string> command = {"xvfb-run", "-a"};
    command.insert(command.end(), args.begin(), args.end());
    std::error_code error;  // the executable itself, wherever it was started from
    const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error && command.size() > 2) command[2] = self.string();
    std::vector<char*> argv;
    for (std::string& a : command) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp("xvfb-run", argv.data());  // returns only on failure
  }
  throw std::runtime_error(*problem);
}

}  // namespace hrad
