// UTF-8 at input (common/utf8.h) and the key builders' use of it (common/param_spec.h).

#include "common/utf8.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "common/param_spec.h"

namespace deltabench {
namespace {

TEST(Utf8, ValidTextPasses) {
  for (const std::string s : {"", "plain ascii", "caf\xC3\xA9", "\xE2\x82\xAC 5",
                              "\xF0\x9F\x9A\x81", "\xEF\xBF\xBD", "\xF4\x8F\xBF\xBF"}) {
    EXPECT_TRUE(IsValidUtf8(s)) << EscapeInvalidUtf8(s);
    EXPECT_EQ(EscapeInvalidUtf8(s), s);
    EXPECT_EQ(Utf8Problem(s), "");
  }
}

// What nlohmann::json refuses to write: Latin-1, stray continuation bytes, overlong forms,
// surrogates, code points above U+10FFFF, sequences cut short.
TEST(Utf8, InvalidTextIsFoundAndEscaped) {
  const struct {
    std::string text;
    std::size_t at;
    std::string escaped;
  } cases[] = {{"caf\xE9", 3, "caf\\xe9"},
               {"\x80x", 0, "\\x80x"},
               {"a\xC0\xAF", 1, "a\\xc0\\xaf"},
               {"\xE0\x80\xAF", 0, "\\xe0\\x80\\xaf"},
               {"\xED\xA0\x80", 0, "\\xed\\xa0\\x80"},
               {"\xF4\x90\x80\x80", 0, "\\xf4\\x90\\x80\\x80"},
               {"ok \xE2\x82", 3, "ok \\xe2\\x82"},
               {"\xFF", 0, "\\xff"}};
  for (const auto& c : cases) {
    EXPECT_FALSE(IsValidUtf8(c.text)) << c.escaped;
    EXPECT_EQ(InvalidUtf8At(c.text), c.at) << c.escaped;
    EXPECT_EQ(EscapeInvalidUtf8(c.text), c.escaped);
    EXPECT_TRUE(IsValidUtf8(EscapeInvalidUtf8(c.text)));
  }
  EXPECT_EQ(Utf8Problem("caf\xE9"), "the byte \\xe9 at offset 3 is not part of a UTF-8 character");
}

struct Named {
  std::string name;
};

// A text key refuses what is not UTF-8, and a bad value's message shows its bytes escaped.
TEST(Utf8, TextKeysRefuseInvalidUtf8AndMessagesEscapeIt) {
  const params::Spec<Named> spec = params::Text<Named>("episode.name", &Named::name, "a name");
  Named n;
  spec.parse(n, "caf\xC3\xA9");
  EXPECT_EQ(n.name, "caf\xC3\xA9");
  try {
    spec.parse(n, "caf\xE9");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\\xe9"), std::string::npos) << e.what();
  }
  n.name = "caf\xE9";  // set in code: Check refuses it too
  try {
    params::Check(n, params::SpecList<Named>{spec});
    FAIL() << "checked";
  } catch (const params::BadValue& e) {
    EXPECT_EQ(std::string(e.what()).find("caf\xE9"), std::string::npos) << "raw bytes in message";
    EXPECT_NE(std::string(e.what()).find(
                  "key 'episode.name' value 'caf\\xe9': expected non-empty UTF-8 text"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace deltabench
