// The shared Solo-12 data must be present in CI: tests that need it would
// otherwise skip, and a suite that silently skips proves nothing.
#include <gtest/gtest.h>

#include "test_support.hpp"

TEST(SharedData, Solo12IsPresentInCi) {
  if (!hycol::test::in_ci() && hycol::test::example_robot_data_dir().empty())
    GTEST_SKIP() << "not in CI; shared data missing at " HYCOL_SHARED_DIR;
  ASSERT_FALSE(hycol::test::example_robot_data_dir().empty())
      << "CI=true and " HYCOL_SHARED_DIR "/robots/example-robot-data is missing";
}
