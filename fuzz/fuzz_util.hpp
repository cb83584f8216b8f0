#pragma once
// Shared by the libFuzzer targets (docs/hardening.md). A parser under fuzzing may return or
// throw core::InputError with a one-line message; anything else — a crash, a sanitizer report,
// another exception type, an empty or multi-line message, a hang or an allocation past
// libFuzzer's -malloc_limit_mb — is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "sonar/core/error.hpp"

namespace sonar::fuzz {

inline std::string bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `parse`; an InputError must carry one non-empty line, other exceptions escape (and
/// libFuzzer reports the abort of the uncaught exception).
template <typename F>
void acceptOrOneLineError(F&& parse) {
  try {
    parse();
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "InputError message is not one line: '%s'\n", what.c_str());
      std::abort();
    }
  }
}

/// For parsers that read a path: the input written to one file of this process, rewritten
/// for every input (TMPDIR or /tmp).
inline std::string asFile(const std::string& content, const char* suffix) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/sonar_fuzz_" +
                           std::to_string(::getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
  return path;
}

}  // namespace sonar::fuzz
