// The inputs that the fuzzers of fuzz/ found (or that stand for what they found), kept in
// tests/fuzz_regressions/<harness>/ and run through the same harnesses: each must end in a
// scene or a clear error, as fuzz/harnesses.h defines it, within a second.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "fuzz/harnesses.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryKeptInputEndsInASceneOrAClearError) {
  const std::map<std::string, std::function<void(const std::string&)>> harnesses = {
      {"obj", fuzz::run_obj}, {"mtl", fuzz::run_mtl}, {"mgf", fuzz::run_mgf}, {"camera", fuzz::run_camera}};
  const fs::path root = fs::path(HRAD_SOURCE_DIR) / "tests" / "fuzz_regressions";
  int inputs = 0;
  for (const auto& [name, run] : harnesses) {
    for (const auto& entry : fs::directory_iterator(root / name)) {
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), {});
      const auto start = std::chrono::steady_clock::now();
      try {
        run(text);
      } catch (const std::exception& e) {
        ADD_FAILURE() << entry.path() << ": " << e.what();
      }
      // A hang, as scripts/fuzz.sh defines it: over a second of the Release build.
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
#ifndef HRAD_SANITIZED
      EXPECT_LT(seconds, 1.0) << entry.path();
#endif
      ++inputs;
    }
  }
  EXPECT_GE(inputs, 10);
}

}  // namespace
}  // namespace hrad
