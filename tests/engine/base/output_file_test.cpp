#include "engine/base/output_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "support/test_files.hpp"

namespace wire::engine {
namespace {

std::string read(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(OutputFile, WritesAndReplacesWhole) {
  test::ScratchDir dir;
  const std::string p = (dir.path() / "a.json").string();
  write_file_atomic(p, "first");
  write_file_atomic(p, "second");
  EXPECT_EQ(read(p), "second");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);  // no temporaries left
}

TEST(OutputFile, FailedProducerLeavesNothing) {
  test::ScratchDir dir;
  const std::string p = (dir.path() / "b.bin").string();
  write_file_atomic(p, "old");
  EXPECT_THROW(produce_file_atomic(p,
                                   [](const std::string& tmp) {
                                     std::ofstream(tmp) << "half";
                                     throw OutputError("stopped");
                                   }),
               OutputError);
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(OutputFile, UnwritableFolderIsAClearError) {
  if (::geteuid() == 0) {
    // root ignores permissions; a path through a regular file fails for everyone.
    test::ScratchDir dir;
    const std::string file = dir.write("plain", "x");
    try {
      write_file_atomic(file + "/out.json", "x");
      FAIL() << "no error";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find(file + "/out.json"), std::string::npos) << e.what();
    }
    EXPECT_THROW(make_output_dir(file + "/sub"), OutputError);
    return;
  }
  test::ScratchDir dir;
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  EXPECT_THROW(write_file_atomic((dir.path() / "x").string(), "x"), OutputError);
}

TEST(OutputFile, CheckingAFileLeavesNothing) {
  test::ScratchDir dir;
  EXPECT_NO_THROW(check_output_file((dir.path() / "a.png").string()));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_THROW(check_output_file((dir.path() / "missing" / "a.png").string()), OutputError);
  EXPECT_THROW(check_output_file(dir.path().string()), OutputError);  // a folder
  const std::string file = dir.write("plain", "x");
  EXPECT_THROW(check_output_file(file + "/a.png"), OutputError);
}

TEST(OutputFile, AFolderMadeForAFailedRunGoesAgain) {
  test::ScratchDir dir;
  const std::filesystem::path deep = dir.path() / "a" / "b" / "c";
  { OutputDir out(deep.string()); EXPECT_TRUE(std::filesystem::is_directory(deep)); }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a"));  // all it made, not only c
  {
    OutputDir out(deep.string());
    out.keep();
  }
  EXPECT_TRUE(std::filesystem::is_directory(deep));
  // It never removes what it did not make, nor a folder that holds something.
  { OutputDir out(deep.string()); }
  EXPECT_TRUE(std::filesystem::is_directory(deep));
  std::filesystem::remove_all(dir.path() / "a");
  {
    OutputDir out(deep.string());
    std::ofstream((deep / "f").string()) << "x";
  }
  EXPECT_TRUE(std::filesystem::exists(deep / "f"));
  // fresh: an existing folder must be empty.
  EXPECT_THROW(OutputDir(deep.string(), true), OutputError);
  std::filesystem::remove(deep / "f");
  EXPECT_NO_THROW(OutputDir(deep.string(), true));
}

}  // namespace
}  // namespace wire::engine
