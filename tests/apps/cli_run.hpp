#pragma once

// Running the sonar binary from tests: exit status, stdout and stderr of one command.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "test_util.hpp"

namespace sonar::test {

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

/// Runs `sonar ARGS` (SONAR_BINARY) and waits for it.
inline CliRun run(const std::string& args) {
  const std::string dir = ::testing::TempDir();
  // ctest runs test cases in parallel: each call gets its own stderr file.
  static int calls = 0;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string err_path =
      dir + "/stderr_" + info->name() + "_" + std::to_string(++calls) + ".txt";
  const std::string cmd = std::string(SONAR_BINARY) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = fileText(err_path);
  return r;
}

/// Newlines in a text.
inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// Lines in a file (0 when it does not exist).
inline std::size_t countLines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace sonar::test
