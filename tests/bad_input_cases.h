#pragma once
// A bad input as the command-line tests give it, and the check that it gets one clear message:
// the exit status, the parts the message must say (the file, the field, the value, what is
// allowed) and one line. Shared by test_bad_inputs.cc and test_bad_inputs_round2.cc.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli_run.h"

namespace isu_test {

struct Case {
  std::string args;
  std::vector<std::string> must_say;
  int status = 2;
  std::string env = "";  // "NAME=value" for this run only
};

inline void expect_one_clear_message(const std::vector<Case>& cases) {
  for (const auto& c : cases) {
    const auto r = run_with_env(c.env, c.args);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.out;
    for (const auto& s : c.must_say) EXPECT_NE(r.out.find(s), std::string::npos) << c.args << ": no \"" << s << "\" in\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one message, one line: " << c.args << "\n" << r.out;
  }
}

// A file in the test's temporary folder with `text`; its path.
inline std::string file(const std::string& name, const std::string& text) {
  const std::string p = temp(name);
  write(p, text);
  return p;
}

}  // namespace isu_test
