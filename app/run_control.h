#pragma once
// What bounds and stops a command that solves: the memory budget and the element limit
// (options), and Ctrl-C or SIGTERM. The first signal asks the solver to stop (StopToken): the
// command unwinds within a second, write_atomically removes its temporary file, and main exits
// with 128 + the signal. Files already complete stay; none is left partial. A second signal
// ends the process at once, as the signal's default action does.

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstddef>

#include "solver/limits.h"

namespace hrad {

// Installs the handlers for the life of the object (once, in main).
class InterruptHandlers {
 public:
  InterruptHandlers();
  ~InterruptHandlers();
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;

 private:
  struct sigaction previous_int_ {
  }, previous_term_{};  // restored on destruction
};

// The request the handlers set; a token that never asks before they are installed.
StopToken interrupt_token();
int interrupt_signal();  // the signal that asked, 0 if none

// Half of the machine's physical memory: a solve that needs more would swap, or share badly.
std::size_t default_memory_budget();

// --max-memory and --max-elements; the limits' stop token is the interrupt's.
void add_limit_options(CLI::App* cmd, Limits& limits);

}  // namespace hrad
