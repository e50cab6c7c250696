#include "app/run_control.h"

#include <unistd.h>

#include <atomic>

#include "app/commands.h"

namespace hrad {

namespace {

// A signal handler can reach only static storage: this flag and the signal's number are the
// program's one piece of global state, written by the handler and read through StopToken.
std::atomic<bool> stop_requested{false};
volatile std::sig_atomic_t stop_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the handler may only touch lock-free atomics");

extern "C" void on_stop_signal(int signal) {
  stop_signal = signal;
  stop_requested.store(true, std::memory_order_relaxed);
}

void install(int signal, struct sigaction* previous) {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal takes the default action: the process ends
  sigaction(signal, &action, previous);
}

}  // namespace

InterruptHandlers::InterruptHandlers() {
  install(SIGINT, &previous_int_);
  install(SIGTERM, &previous_term_);
}

InterruptHandlers::~InterruptHandlers() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

StopToken interrupt_token() { return StopToken(&stop_requested); }
int interrupt_signal() { return stop_signal; }

std::size_t default_memory_budget() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2 : 0;
}

void add_limit_options(CLI::App* cmd, Limits& limits) {
  limits.max_bytes = default_memory_budget();
  limits.stop = interrupt_token();
  cmd->add_option("--max-memory", limits.max_bytes,
                  "Memory budget of a solve, in bytes or with a unit (8GB, 512MB; 1024-based); a refinement that "
                  "would pass it stops with an error (hmcr's epsilon search takes it as too fine). 0: none. "
                  "Default: half the physical memory")
      ->transform(CLI::AsSizeValue(false));
  cmd->add_option("--max-elements", limits.max_elements, "No solve makes more elements than this (0: no limit)")
      ->check(non_negative_number)
      ->capture_default_str();
}

}  // namespace hrad
