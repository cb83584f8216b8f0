#include "sonar/core/error.hpp"

#include <gtest/gtest.h>

namespace sonar::core {
namespace {

TEST(InputError, MessagesStayOnOneLineWhateverTheyQuote) {
  EXPECT_EQ(oneLine("plain: text\twith a tab"), "plain: text\twith a tab");
  EXPECT_EQ(oneLine(std::string("a\nb\rc\x01\x7f") + '\0'), "a\\nb\\rc\\x01\\x7f\\x00");
  // yaml-cpp quotes the offending byte of a bad escape: found by config_fuzzer
  // (fuzz/corpus/config/crash-bad-escape.yaml).
  const InputError e("c.yaml", "", "not valid YAML: unknown escape character: \n");
  EXPECT_STREQ(e.what(), "c.yaml: not valid YAML: unknown escape character: \\n");
  EXPECT_STREQ(InputError("line\nbreak").what(), "line\\nbreak");
}

}  // namespace
}  // namespace sonar::core
