#include "vis/display.h"

#include <X11/Xlib.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <random>
#include <stdexcept>

namespace hrad {

std::optional<std::string> display_problem() {
  const char* name = std::getenv("DISPLAY");
  const std::string hint =
      "offscreen rendering needs an X server, and hrad starts Xvfb when there is none: install it "
      "(Debian package xvfb; scripts/setup.sh does), or run the command under `xvfb-run -a`";
  if (!name || !*name) return "no DISPLAY is set; " + hint;
  // Opening the display here turns VTK's abort on a missing server into a clear message.
  Display* display = XOpenDisplay(name);
  if (!display) return "cannot open X display '" + std::string(name) + "'; " + hint;
  XCloseDisplay(display);
  return std::nullopt;
}

Xvfb::~Xvfb() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
}

std::unique_ptr<Xvfb> ensure_display() {
  const auto problem = display_problem();
  if (!problem) return nullptr;
  // A random display number, not the lowest free one: a server exiting at the same time would
  // remove the socket of a new server on its number.
  std::random_device random;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const std::string display = std::string(":").append(std::to_string(100 + random() % 30000));
    const pid_t pid = ::fork();
    if (pid < 0) break;
    if (pid == 0) {  // the child becomes Xvfb, quietly
      const int null = ::open("/dev/null", O_RDWR);
      ::dup2(null, STDIN_FILENO), ::dup2(null, STDOUT_FILENO), ::dup2(null, STDERR_FILENO);
      // -noreset: a server resets when its last client leaves, refusing connections meanwhile.
      ::execlp("Xvfb", "Xvfb", display.c_str(), "-noreset", "-nolisten", "tcp", "-screen", "0", "1920x1200x24",
               static_cast<char*>(nullptr));
      ::_exit(127);
    }
    auto server = std::make_unique<Xvfb>(pid, display);
    ::setenv("DISPLAY", display.c_str(), 1);
    for (int wait = 0; wait < 200; ++wait) {  // up to 10 s on a loaded machine
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {  // it exited: no Xvfb, or the number was taken
        server->forget();
        if (WIFEXITED(status) && WEXITSTATUS(status) == 127) attempt = 8;
        break;
      }
      if (!display_problem()) return server;
      ::usleep(50000);
    }
  }
  ::unsetenv("DISPLAY");
  throw std::runtime_error(*problem + " (Xvfb could not be started)");
}

}  // namespace hrad
