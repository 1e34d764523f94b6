// A test fixture with a fresh directory of its own, removed afterwards.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

namespace alm::test {

class TempDirTest : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("alm_test." + std::string(::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) + "." +
                                std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  /// A path inside the directory.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string file(const std::string& name) const { return path(name); }
};

}  // namespace alm::test
