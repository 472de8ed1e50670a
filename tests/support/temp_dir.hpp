#pragma once
// A test's own temporary directory under ::testing::TempDir() (made fresh in SetUp, removed
// in TearDown: tests write nowhere else), and the small file helpers the I/O tests share.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dobtc/errors.hpp"

namespace dobtc::testing {

/// The whole content of `path` ("" if it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TempDirTest : public ::testing::Test {
 protected:
  /// `tag` names the directory: <TempDir>/dobtc-<tag>-<pid>.
  explicit TempDirTest(std::string tag) : tag_(std::move(tag)) {}
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("dobtc-" + tag_ + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// A path inside the directory.
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) { return ReadFile(path); }
  /// The names in directory `d`.
  static std::set<std::string> Names(const std::string& d) {
    std::set<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(d))
      out.insert(e.path().filename().string());
    return out;
  }
  /// The message of the InputError `f` throws ("" if it throws none).
  static std::string ErrorOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path dir_;

 private:
  std::string tag_;
};

}  // namespace dobtc::testing
