#pragma once
// Refusal cases for the command-line tests: each command runs in an empty directory of its own and
// must exit with the expected code, print a message containing the expected text, not crash, and
// leave that directory empty (no output, not even OUT.tmp).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/shell.h"

namespace rcap::testing {

struct RefusalCase {
  std::string command;  ///< run inside the case's own empty directory
  int code;             ///< expected exit status
  std::string message;  ///< a substring of the output
};

inline void ExpectRefusals(const std::string& suite, const std::string& test, const std::vector<RefusalCase>& cases) {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string dir = FreshTempDir(suite, test + "_" + std::to_string(i));
    const ShellResult r = Shell("cd " + dir + " && " + cases[i].command);
    EXPECT_EQ(r.code, cases[i].code) << cases[i].command << "\n" << r.output;
    EXPECT_NE(r.output.find(cases[i].message), std::string::npos)
        << cases[i].command << "\nexpected: " << cases[i].message << "\ngot: " << r.output;
    EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
    EXPECT_TRUE(DirEntries(dir).empty()) << cases[i].command << " left files behind";
  }
}

}  // namespace rcap::testing
