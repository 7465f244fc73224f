// Messages about user input: located, and safe to print whatever the input held.
#include "engine/base/error.hpp"

#include <gtest/gtest.h>

namespace wire::engine {
namespace {

TEST(Error, PrintableLeavesTextAndUnicodeAlone) {
  EXPECT_EQ(printable("racks[0].rows: must be between 1 and 20000"), "racks[0].rows: must be between 1 and 20000");
  EXPECT_EQ(printable("Lagerhalle Süd — 北倉庫 🚚"), "Lagerhalle Süd — 北倉庫 🚚");
}

TEST(Error, PrintableEscapesWhatHidesOrReordersText) {
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\u{0000}b");
  EXPECT_EQ(printable("tab\there\nline\x1b[31m"), "tab\\u{0009}here\\u{000A}line\\u{001B}[31m");
  EXPECT_EQ(printable("a\u200bb"), "a\\u{200B}b");           // zero-width space
  EXPECT_EQ(printable("id\u202Efdp.exe"), "id\\u{202E}fdp.exe");  // right-to-left override
  EXPECT_EQ(printable("\u2066x\u2069"), "\\u{2066}x\\u{2069}");   // isolates
  EXPECT_EQ(printable("\ufeffname"), "\\u{FEFF}name");         // byte-order mark
  EXPECT_EQ(printable("\xc2\x85"), "\\u{0085}");               // a C1 control
}

TEST(Error, PrintableShowsBytesThatAreNotUtf8) {
  EXPECT_EQ(printable("\xff\xfe"), "\\xFF\\xFE");
  EXPECT_EQ(printable("\xc0\xaf"), "\\xC0\\xAF");      // an overlong '/'
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");  // a UTF-16 surrogate
  EXPECT_EQ(printable("ok\xe2\x82"), "ok\\xE2\\x82");  // cut short
}

TEST(Error, WarningsAndErrorsShareTheirForm) {
  const InputWarning w{{"x.yaml", 3, 7}, "incidents.onset", "late"};
  EXPECT_EQ(to_string(w), "x.yaml:3:7: warning: incidents.onset: late");
  EXPECT_EQ(to_string(w, true), "x.yaml:3:7: error: incidents.onset: late");
  EXPECT_EQ(to_string(InputWarning{{"x.yaml", 0, 0}, "", "m"}), "x.yaml: warning: m");
}

}  // namespace
}  // namespace wire::engine
