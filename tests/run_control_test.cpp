// Resource limits and interruption: a refinement that would pass the memory budget or the
// element limit stops with an error that says what to change; a stop request (Ctrl-C, SIGTERM)
// ends a command within a second, leaving no partial file.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A stop within a second is the Release build's promise; instrumented, the code between two
// checks runs several times slower.
#ifdef HRAD_SANITIZED
constexpr double stop_seconds = 3;
#else
constexpr double stop_seconds = 1;
#endif

SolveOptions tp() {
  SolveOptions o;
  o.oracle = "tp";
  o.information_samples = 0;
  return o;
}

SolveOptions fine_tp() {
  SolveOptions o = tp();
  o.eps = 1e-6;  // would refine to the minimum area everywhere: millions of links
  return o;
}

TEST(Limits, AnEpsilonThatWouldPassTheMemoryBudgetStopsWithAnError) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  SolveOptions o = fine_tp();
  o.limits.max_bytes = 64ull << 20;
  const std::string message = test::message_of([&] { solve(scene, caster, o); });
  EXPECT_NE(message.find("more than the budget of 64.0 MiB (--max-memory)"), std::string::npos) << message;
  EXPECT_NE(message.find("raise --eps"), std::string::npos) << message;
  EXPECT_THROW(solve(scene, caster, o), LimitExceeded);
}

TEST(Limits, TheElementLimitStopsLinkHrAndHmcr) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  SolveOptions o = fine_tp();
  o.limits.max_elements = 2000;
  EXPECT_NE(test::message_of([&] { solve(scene, caster, o); }).find("passed 2000 elements (--max-elements)"),
            std::string::npos);
  o.method = "hmcr";
  o.eps = 1e-9;
  o.rays = 200000;
  EXPECT_THROW(solve(scene, caster, o), LimitExceeded);
}

TEST(Limits, TheSearchTakesTheBudgetForTooFineAndFailsOnlyIfNothingComesClose) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  SolveOptions o = tp();
  o.target_elements = 200;
  o.limits.max_bytes = 8ull << 20;  // 200 leaves need about 2 MiB, and trials at 10x as many more
  const Solution s = solve(scene, caster, o);
  EXPECT_NEAR(s.stats.leaves, 200, 6);
  o.target_elements = 2000;  // about 20 MiB
  const std::string message = test::message_of([&] { solve(scene, caster, o); });
  EXPECT_NE(message.find("(for 2000 leaves; within the limits, eps"), std::string::npos) << message;
}

TEST(Limits, TheRowCorrectionsArraysAreCountedBeforeTheyAreMade) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  SolveOptions o = tp();
  o.eps = 30;  // about 2,000 leaves, whose corrections hold a million floats
  const Solution s = solve(scene, caster, o);
  // Just above what the leaves and links alone need: the corrections' floats pass it.
  o.limits.max_bytes = estimated_bytes(s.stats.leaves, s.stats.links) + (1 << 20);
  const std::string message = test::message_of([&] { solve(scene, caster, o); });
  EXPECT_NE(message.find("--max-memory"), std::string::npos) << message;
  o.correct_rows = false;
  EXPECT_NO_THROW(solve(scene, caster, o));
}

TEST(Stop, ARequestFromAnotherThreadEndsASolveWithinASecond) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  std::atomic<bool> flag{false};
  for (const std::string method : {"hr", "hmcr"}) {
    SolveOptions o = fine_tp();
    o.method = method;
    o.rays = 1ull << 40;
    o.eps = 1e-9;
    o.limits.stop = StopToken(&flag);
    flag = false;
    Clock::time_point asked;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      asked = Clock::now();
      flag = true;
    });
    EXPECT_THROW(solve(scene, caster, o), StopRequested) << method;
    const double late = std::chrono::duration<double>(Clock::now() - asked).count();
    stopper.join();
    EXPECT_LT(late, stop_seconds) << method;
  }
}

// Starts hrad, sends `signal` once `ready` holds (or after `after` seconds), and reports how it
// ended and how long after the signal.
struct Interrupted {
  int exit_code = -1;
  double seconds_after_signal = 0;
  std::string err;
};
Interrupted interrupt_hrad(const std::vector<std::string>& args, int signal, const std::function<bool()>& ready,
                           double timeout = 60) {
  const test::TempDir logs;
  const fs::path err = logs.path() / "err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(HRAD_EXECUTABLE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execv(HRAD_EXECUTABLE, argv.data());
    ::_exit(127);
  }
  Interrupted r;
  const auto start = Clock::now();
  while (!ready() && std::chrono::duration<double>(Clock::now() - start).count() < timeout)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto sent = Clock::now();
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.seconds_after_signal = std::chrono::duration<double>(Clock::now() - sent).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

std::function<bool()> after(double seconds) {
  const auto start = Clock::now();
  return [=] { return std::chrono::duration<double>(Clock::now() - start).count() >= seconds; };
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  return names;
}

TEST(Interruption, SigintStopsASolveWithinASecondAndWritesNothing) {
  const test::TempDir out;
  const Interrupted r =
      interrupt_hrad({"solve", "--oracle", "tp", "--eps", "1e-9", "--threads", "2", "--output", out.path().string()},
                     SIGINT, after(1.5));
  EXPECT_EQ(r.exit_code, 128 + SIGINT) << r.err;
  EXPECT_LT(r.seconds_after_signal, stop_seconds);
  EXPECT_NE(r.err.find("stopped by SIGINT"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(out.path()).empty());
}

TEST(Interruption, SigtermStopsABenchInItsReferenceAndWritesNothing) {
  const test::TempDir out;
  const Interrupted r =
      interrupt_hrad({"bench", "--reference-points", "1000000", "--threads", "2", "--output", out.path().string()},
                     SIGTERM, after(1.5));
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.err;
  EXPECT_LT(r.seconds_after_signal, stop_seconds);
  EXPECT_TRUE(files_in(out.path()).empty());
}

TEST(Interruption, ACompareStoppedAfterItsFirstOracleKeepsThatFileWholeAndNoTemporary) {
  const test::TempDir out;
  const fs::path first = out.path() / "tp.vtu";
  const Interrupted r = interrupt_hrad(
      {"compare", "--oracles", "tp", "ks", "ti", "--target-elements", "3000", "--threads", "2", "--output",
       out.path().string()},
      SIGINT, [&] { return fs::exists(first); }, 600);
  ASSERT_TRUE(fs::exists(first)) << r.err;
  EXPECT_EQ(r.exit_code, 128 + SIGINT) << r.err;
  EXPECT_LT(r.seconds_after_signal, stop_seconds);
  for (const std::string& name : files_in(out.path())) EXPECT_EQ(name.find(".partial-"), std::string::npos) << name;
  // Whole: an XML file that ends with its closing tag.
  std::ifstream in(first);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.rfind("</VTKFile>"), std::string::npos);
}

TEST(Interruption, TheMemoryBudgetFailsACommandBeforeItWritesAnything) {
  const test::TempDir out;
  const auto r = test::run_hrad(
      {"solve", "--oracle", "tp", "--eps", "1e-6", "--max-memory", "32MB", "--output", out.path().string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(out.path()).empty());
}

}  // namespace
}  // namespace hrad
