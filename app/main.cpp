// hrad: hierarchical radiosity with information-theory refinement oracles.

#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/run_control.h"

int main(int argc, char** argv) {
  CLI::App app("hrad: hierarchical radiosity with information-theory refinement oracles");
  app.set_version_flag("--version", std::string("hrad ") + HRAD_VERSION);
  app.require_subcommand(1);
  hrad::add_info_command(app);
  hrad::add_solve_command(app);
  hrad::add_render_command(app);
  hrad::add_compare_command(app);
  hrad::add_reference_commands(app);
  hrad::add_bench_command(app);
  const hrad::InterruptHandlers interrupts;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hrad::StopRequested&) {
    const int signal = hrad::interrupt_signal();
    std::cerr << "hrad: stopped by " << (signal == SIGTERM ? "SIGTERM" : "SIGINT")
              << ": no output was left partial; files written before it are complete\n";
    return 128 + signal;
  } catch (const std::exception& e) {
    std::cerr << "hrad: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
