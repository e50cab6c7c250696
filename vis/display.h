#pragma once
// Debian's VTK renders only through X (no OSMesa, no EGL), so every offscreen figure needs an
// X server: the one in DISPLAY, or a private Xvfb started for the command.

#include <sys/types.h>

#include <memory>
#include <optional>
#include <string>

namespace hrad {

// Why no X display can be opened, with what to do about it; nullopt when one can.
std::optional<std::string> display_problem();

// A private Xvfb, stopped when this is destroyed.
class Xvfb {
 public:
  Xvfb(pid_t pid, std::string display) : pid_(pid), display_(std::move(display)) {}
  ~Xvfb();
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  const std::string& display() const { return display_; }
  void forget() { pid_ = -1; }  // it has exited and been reaped

 private:
  pid_t pid_;
  std::string display_;
};

// Makes sure this process can render: returns null if DISPLAY opens; otherwise starts Xvfb on
// a free display, points DISPLAY at it and returns it, to keep alive while rendering; otherwise
// throws saying what to install.
std::unique_ptr<Xvfb> ensure_display();

}  // namespace hrad
