// The tests' INI editing: the first key line matching is edited, never a comment that quotes it;
// a missing match names the text it was looked for in.
#include "tests/support/ini_edit.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rcap::testing {
namespace {

TEST(IniEditTest, ReplaceFirstSkipsCommentLines) {
  std::string text = "# the bar = 1.0 line\n  ; bar = 1.0\nbar = 1.0\nbar = 1.0\n";
  ReplaceFirstInIni(text, "bar = 1.0", "bar = 0.5", "t.ini");
  EXPECT_EQ(text, "# the bar = 1.0 line\n  ; bar = 1.0\nbar = 0.5\nbar = 1.0\n");
  std::string tail = "a = 1\n# b = 2\nb = 2\n";
  ReplaceFirstInIni(tail, "\nb = 2", "\nb = 3", "t.ini");  // a match that begins with the newline before its line
  EXPECT_EQ(tail, "a = 1\n# b = 2\nb = 3\n");
  std::string mid = "[move.plunge]\npress_force_N = 1 2\n";
  ReplaceFirstInIni(mid, "1 2", "3 4", "t.ini");  // a match within a key line, not at its start
  EXPECT_EQ(mid, "[move.plunge]\npress_force_N = 3 4\n");
  std::string first = "gamma = 0.9\n";  // a match at the very start of the text
  ReplaceFirstInIni(first, "gamma = 0.9", "gamma = 0.95", "t.ini");
  EXPECT_EQ(first, "gamma = 0.95\n");
}

TEST(IniEditTest, OnlyCommentMatchesThrowNamingTheFile) {
  std::string text = "# bar = 1.0\nbar = 2.0\n";
  try {
    ReplaceFirstInIni(text, "bar = 1.0", "bar = 0.5", "peg.ini");
    ADD_FAILURE() << "replaced a match in a comment";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "'bar = 1.0' not in peg.ini outside its comments");
  }
  EXPECT_EQ(text, "# bar = 1.0\nbar = 2.0\n");
}

TEST(IniEditTest, CommentLinesAreThoseWhoseFirstCharacterIsHashOrSemicolon) {
  const std::string text = "a = 1 # not a comment line\n\t# one\n;two\nb = 2\n";
  EXPECT_FALSE(OnIniCommentLine(text, text.find("not")));
  EXPECT_TRUE(OnIniCommentLine(text, text.find("one")));
  EXPECT_TRUE(OnIniCommentLine(text, text.find("two")));
  EXPECT_FALSE(OnIniCommentLine(text, text.find("b = 2")));
  EXPECT_FALSE(OnIniCommentLine(text, text.find("\nb = 2")));  // the newline before a key line
  EXPECT_FALSE(OnIniCommentLine(text, 0));
}

}  // namespace
}  // namespace rcap::testing
