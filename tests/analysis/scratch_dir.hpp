#pragma once
// A fresh, empty scratch directory per test under the build tree (removed at the start, kept after
// the test for inspection).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include "tests/test_paths.hpp"

namespace hmco::results::testing {

inline std::filesystem::path scratch_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(hmco::test::binary_dir()) / "tests" / "analysis" / "scratch" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace hmco::results::testing
