// Test helper: a scratch folder of this process alone, TempDir()/PREFIX-PID.
// ctest runs each test case as its own process, in parallel, and other
// checkouts may run the same tests at the same time: the pid keeps them apart.
// The folder is made empty on first use (a leftover of an earlier process of
// the same pid goes) and removed when the process ends normally, but only if
// every test passed: a failed test's files stay for the reader, and the
// folder's path is printed. Forked children must end with _exit (no static
// destructors run); a child that calls exit() removes nothing either, as only
// the process that made a folder removes it.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <system_error>

namespace scanshade::test {

namespace detail {

class scratch_folders {
 public:
  scratch_folders() = default;
  scratch_folders(const scratch_folders&) = delete;
  scratch_folders& operator=(const scratch_folders&) = delete;
  // At the process's normal end, after RUN_ALL_TESTS (gtest's UnitTest was made
  // before this, so it is still there). Nothing here throws: the error_code
  // overloads.
  ~scratch_folders() {
    if (::getpid() != owner_) return;
    const bool passed = testing::UnitTest::GetInstance()->Passed();
    for (const auto& [prefix, dir] : dirs_) {
      if (!passed) {
        std::fprintf(stderr, "scratch folder kept (a test failed): %s\n", dir.c_str());
        continue;
      }
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }
  const std::string& get(const std::string& prefix) {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto it = dirs_.find(prefix);
    if (it == dirs_.end()) {
      const std::filesystem::path d =
          std::filesystem::path(testing::TempDir()) / (prefix + "-" + std::to_string(owner_));
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
      std::filesystem::create_directories(d);
      it = dirs_.emplace(prefix, d.string()).first;
    }
    return it->second;
  }

 private:
  const pid_t owner_ = ::getpid();
  std::mutex mutex_;
  std::map<std::string, std::string> dirs_;  // prefix -> folder
};

}  // namespace detail

// The folder TempDir()/PREFIX-PID (made on the first call), as a string:
// most callers append "/file".
inline const std::string& scratch_dir(const char* prefix) {
  static detail::scratch_folders folders;
  return folders.get(prefix);
}

}  // namespace scanshade::test
