#pragma once

// Helpers shared by the test binaries.

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "sonar/core/error.hpp"

namespace sonar::test {

/// A file's contents ("" when it does not exist).
inline std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Message of the core::InputError `f` throws, or "(no error)".
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

/// Seed for property tests: SONAR_TEST_SEED when set, else `fallback`. Print it on failure.
inline std::uint64_t testSeed(std::uint64_t fallback = 2024) {
  const char* env = std::getenv("SONAR_TEST_SEED");
  return env ? std::strtoull(env, nullptr, 10) : fallback;
}

}  // namespace sonar::test
