#pragma once
// The window tests (the viewer) need an X display: this gtest environment starts `Xvfb
// -displayfd` when DISPLAY is unset, points DISPLAY at it, and stops it when the tests end.
// Register it once per test executable:
//   const auto *const kXvfb = ::testing::AddGlobalTestEnvironment(new test::XvfbEnvironment);
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace sl::test {

// Starts `Xvfb -displayfd` when DISPLAY is unset and stops it when the tests end.
class XvfbEnvironment : public ::testing::Environment {
public:
  void SetUp() override {
    if (std::getenv("DISPLAY")) return;
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    pid_ = fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      close(fds[0]);
      const std::string fd = std::to_string(fds[1]);
      std::freopen("/dev/null", "w", stderr);
      execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1024x768x24", "-nolisten",
             "tcp", (char *)nullptr);
      _exit(127);
    }
    close(fds[1]);
    std::string number;
    char ch;
    while (read(fds[0], &ch, 1) == 1 && ch != '\n') number += ch;
    close(fds[0]);
    ASSERT_FALSE(number.empty()) << "Xvfb did not start (package xvfb)";
    setenv("DISPLAY", (":" + number).c_str(), 1);
  }
  void TearDown() override {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }

private:
  pid_t pid_ = -1;
};

} // namespace sl::test
