// Temporary folders for tests: a fresh one by name, or one per test in a
// fixture, removed after it.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace bipedgen::test_support {

// "<stem>_<name>_<pid>" under the system's temporary directory, emptied and created.
inline std::filesystem::path FreshTempDir(const std::string& stem, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (stem + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A fixture whose every test has its own folder dir_ (named after the test),
// removed after it.
class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(std::string stem) : stem_(std::move(stem)) {}
  void SetUp() override { dir_ = FreshTempDir(stem_, ::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes text (bytes as given) to a file in dir_; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::filesystem::path dir_;

 private:
  std::string stem_;
};

}  // namespace bipedgen::test_support
