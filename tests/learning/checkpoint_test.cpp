#include "learning/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_files.hpp"

namespace wire::learning {
namespace {

using test::ScratchDir;
using test::slurp;
void spit(const std::string& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::string error_of(const std::string& path) {
  try {
    read_checkpoint(path);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, RoundTripsSectionsAndMetadata) {
  ScratchDir dir;
  Checkpoint c;
  c.meta = R"({"kind":"last"})";
  c.sections["agent"] = std::string("\0\1\2weights", 10);
  c.sections["replay"] = std::string(100000, 'r');
  const std::string p = dir.path().string() + "/last";
  write_checkpoint(p, c);
  const Checkpoint back = read_checkpoint(p);
  EXPECT_EQ(back.meta, c.meta);
  EXPECT_EQ(back.sections, c.sections);
  EXPECT_EQ(back.section("agent", p), c.sections["agent"]);
  EXPECT_THROW(back.section("critic", p), CheckpointError);
  // Nothing but the file itself is left in the folder (the temporary is renamed).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(Checkpoint, TruncatedCorruptedAndForeignFilesAreOneLineErrors) {
  ScratchDir dir;
  Checkpoint c;
  c.meta = "{}";
  c.sections["agent"] = std::string(5000, 'a');
  const std::string p = dir.path().string() + "/ck";
  write_checkpoint(p, c);
  const std::string good = slurp(p);
  for (size_t cut : {good.size() - 1, good.size() / 2, size_t(30), size_t(10), size_t(0)}) {
    spit(p, good.substr(0, cut));
    const std::string e = error_of(p);
    EXPECT_FALSE(e.empty()) << cut;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x20;
  spit(p, flipped);
  EXPECT_NE(error_of(p).find("checksum"), std::string::npos) << error_of(p);
  spit(p, "PK\3\4 a zip file, say a PyTorch checkpoint");
  EXPECT_NE(error_of(p).find("not a wire checkpoint"), std::string::npos);
  EXPECT_NE(error_of(dir.path().string() + "/absent").find("no such checkpoint"), std::string::npos);
  EXPECT_NE(error_of(dir.path().string()).find("directory"), std::string::npos);
}

}  // namespace
}  // namespace wire::learning
