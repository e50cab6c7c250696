#include "vis/display.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

namespace hrad {
namespace {

// Restores DISPLAY after the test changes it.
class DisplayEnvironment : public testing::Test {
 protected:
  void SetUp() override {
    if (const char* d = std::getenv("DISPLAY")) saved_ = d;
  }
  void TearDown() override {
    if (saved_.empty())
      unsetenv("DISPLAY");
    else
      setenv("DISPLAY", saved_.c_str(), 1);
  }
  std::string saved_;
};

TEST_F(DisplayEnvironment, NoDisplaySaysWhatToRun) {
  unsetenv("DISPLAY");
  auto problem = display_problem();
  ASSERT_TRUE(problem.has_value());
  EXPECT_THAT(*problem, testing::HasSubstr("xvfb-run -a"));
}

TEST_F(DisplayEnvironment, UnreachableDisplayIsReportedNotFatal) {
  setenv("DISPLAY", ":987", 1);
  auto problem = display_problem();
  ASSERT_TRUE(problem.has_value());
  EXPECT_THAT(*problem, testing::HasSubstr("cannot open X display ':987'"));
}

}  // namespace
}  // namespace hrad
