// Hostile and malformed YAML is refused before any tree is built.
#include "engine/scenario/yaml_guard.hpp"

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace wire::engine {
namespace {

using test::expect_input_error;

TEST(YamlGuard, AcceptsAPlainScenario) { EXPECT_NO_THROW(guard_yaml(test::minimal_scenario(), "ok.yaml")); }

TEST(YamlGuard, RefusesDeepFlowNesting) {
  const std::string text = "a: " + std::string(200000, '[') + std::string(200000, ']') + "\n";
  const InputError e = expect_input_error([&] { guard_yaml(text, "deep.yaml"); });
  EXPECT_NE(e.message().find("nesting deeper than 64"), std::string::npos) << e.what();
  EXPECT_EQ(e.key().substr(0, 7), "a[0][0]");
  EXPECT_EQ(e.loc().file, "deep.yaml");
  EXPECT_EQ(e.loc().line, 1);
}

TEST(YamlGuard, RefusesDeepBlockNesting) {
  std::string text;
  for (int i = 0; i < 300; ++i) text += std::string(i, ' ') + "k" + std::to_string(i) + ":\n";
  const InputError e = expect_input_error([&] { guard_yaml(text, "deep.yaml"); });
  EXPECT_NE(e.message().find("nesting"), std::string::npos) << e.what();
  EXPECT_EQ(e.loc().line, 65);
}

TEST(YamlGuard, RefusesCompactNestedSequences) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "- ";
  text += "x\n";
  const InputError e = expect_input_error([&] { guard_yaml(text, "seq.yaml"); });
  EXPECT_NE(e.message().find("nesting"), std::string::npos) << e.what();
}

TEST(YamlGuard, RefusesAliasExpansionBomb) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 12; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    text += "]\n";
  }
  const InputError e = expect_input_error([&] { guard_yaml(text, "bomb.yaml"); });
  EXPECT_NE(e.message().find("alias expansion"), std::string::npos) << e.what();
  EXPECT_GT(e.loc().line, 1);
  EXPECT_EQ(e.key().substr(0, 1), "a");
}

TEST(YamlGuard, AllowsModestAliases) {
  EXPECT_NO_THROW(guard_yaml("a: &s {size: [1, 2, 3]}\nb: *s\nc: *s\n", "alias.yaml"));
}

TEST(YamlGuard, RefusesDuplicateKeysWithTheSecondOnesLine) {
  const std::string text = "version: 1\nname: x\nfloor:\n  size: [1, 2]\n  size: [3, 4]\n";
  const InputError e = expect_input_error([&] { guard_yaml(text, "dup.yaml"); });
  EXPECT_NE(e.message().find("duplicate key 'size'"), std::string::npos) << e.what();
  EXPECT_EQ(e.key(), "floor.size");
  EXPECT_EQ(e.loc().line, 5);
  EXPECT_EQ(e.loc().column, 3);
}

TEST(YamlGuard, RefusesDuplicateKeysInFlowMaps) {
  const InputError e = expect_input_error([&] { guard_yaml("s:\n  - {id: a}\n  - {id: b, id: c}\n", "dup.yaml"); });
  EXPECT_NE(e.message().find("duplicate key 'id'"), std::string::npos) << e.what();
  EXPECT_EQ(e.key(), "s[1].id");
  EXPECT_EQ(e.loc().line, 3);
}

TEST(YamlGuard, RefusesSeveralDocuments) {
  const InputError e = expect_input_error([&] { guard_yaml("a: 1\n---\nb: 2\n", "two.yaml"); });
  EXPECT_NE(e.message().find("more than one YAML document"), std::string::npos) << e.what();
  EXPECT_EQ(e.loc().line, 2);
}

TEST(YamlGuard, RefusesEmptyAndBlankFiles) {
  for (const std::string text : {"", "   \n\n\t\n"}) {
    const InputError e = expect_input_error([&] { guard_yaml(text, "empty.yaml"); });
    EXPECT_NE(e.message().find("empty"), std::string::npos) << e.what();
  }
  const InputError e = expect_input_error([&] { guard_yaml("# only a comment\n", "c.yaml"); });
  EXPECT_NE(e.message().find("no YAML document"), std::string::npos) << e.what();
}

TEST(YamlGuard, RefusesBinaryGarbage) {
  std::string junk = "version: 1\n";
  for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) & 0xff));
  const InputError e = expect_input_error([&] { guard_yaml(junk, "junk.bin"); });
  EXPECT_TRUE(e.message().find("binary") != std::string::npos || e.message().find("UTF-8") != std::string::npos ||
              e.message().find("control character") != std::string::npos)
      << e.what();
  EXPECT_EQ(e.loc().line, 2);
}

TEST(YamlGuard, RefusesInvalidUtf8AtItsColumn) {
  const InputError e = expect_input_error([&] { guard_yaml("name: ab\xff\xfe\n", "u.yaml"); });
  EXPECT_NE(e.message().find("UTF-8"), std::string::npos);
  EXPECT_EQ(e.loc().line, 1);
  EXPECT_EQ(e.loc().column, 9);
}

TEST(YamlGuard, AcceptsUtf8TextAndBom) {
  EXPECT_NO_THROW(guard_yaml("\xEF\xBB\xBF" "description: Lager \xC3\xBC" "ber 3 m\n", "bom.yaml"));
}

TEST(YamlGuard, RefusesOversizedFiles) {
  const std::string big = "description: \"" + std::string(5u << 20, 'x') + "\"\n";
  const InputError e = expect_input_error([&] { guard_yaml(big, "big.yaml"); });
  EXPECT_NE(e.message().find("more than the 4194304 (4 MiB)"), std::string::npos) << e.what();
  // One byte over is said so, not "4096 KiB, more than 4096 KiB".
  const InputError one = expect_input_error([&] { guard_yaml(std::string((4u << 20) + 1, '#'), "one.yaml"); });
  EXPECT_NE(one.message().find("file is 4194305 bytes, more than the 4194304"), std::string::npos) << one.what();
  EXPECT_NO_THROW(check_scenario_size(4u << 20, "exact.yaml"));
}

TEST(YamlGuard, ReportsSyntaxErrorsWithLineAndColumn) {
  const InputError e = expect_input_error([&] { guard_yaml("version: 1\nfloor: {size: [1, 2\n", "syn.yaml"); });
  EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();
  EXPECT_GE(e.loc().line, 2);
  EXPECT_GT(e.loc().column, 0);
}

TEST(YamlGuard, RefusesComplexKeys) {
  const InputError e = expect_input_error([&] { guard_yaml("? [a, b]\n: 1\n", "k.yaml"); });
  EXPECT_NE(e.message().find("complex"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace wire::engine
