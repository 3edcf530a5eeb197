// UTF-8 validation of text stored in HDF5 attributes.
#include "planner/base/utf8.h"

#include <gtest/gtest.h>

namespace rcap {
namespace {

TEST(Utf8Test, FindsTheFirstInvalidByte) {
  EXPECT_EQ(FirstInvalidUtf8(""), std::string::npos);
  EXPECT_EQ(FirstInvalidUtf8("plain ASCII"), std::string::npos);
  EXPECT_EQ(FirstInvalidUtf8("\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), std::string::npos);  // é € 😀
  EXPECT_EQ(FirstInvalidUtf8("ab\xe9" "cd"), 2u);             // Latin-1 é
  EXPECT_EQ(FirstInvalidUtf8("\xc0\xaf"), 0u);                // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8("\xed\xa0\x80"), 0u);            // a UTF-16 surrogate
  EXPECT_EQ(FirstInvalidUtf8("\xf4\x90\x80\x80"), 0u);        // above U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("x\xe2\x82"), 1u);               // cut off
  EXPECT_EQ(FirstInvalidUtf8("\x80"), 0u);                    // a lone continuation byte
}

TEST(Utf8Test, RequireNamesTheLineAndSanitizeReplaces) {
  try {
    RequireUtf8("a\nb\n\xe9t\xe9\n", "f.ini");
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("f.ini:3: not valid UTF-8", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(RequireUtf8("\xc3\xa9t\xc3\xa9", "f.ini"));
  EXPECT_EQ(SanitizeUtf8("--out caf\xe9.h5"), "--out caf?.h5");
  EXPECT_EQ(SanitizeUtf8("caf\xc3\xa9"), "caf\xc3\xa9");
}

}  // namespace
}  // namespace rcap
