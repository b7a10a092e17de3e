#include "dropd/io/atomic_file_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::FolderEntries;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFileWriterTest, NothingVisibleUntilCommit) {
  const auto dir = dropd::testing::ScratchDir();
  const auto target = dir / "out.txt";
  AtomicFileWriter writer(target);
  writer.Write("hello\n");
  writer.stream().flush();
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_EQ(writer.temporary_path().parent_path(), dir);
  writer.Commit();
  EXPECT_EQ(ReadAll(target), "hello\n");
  EXPECT_THAT(FolderEntries(dir), ElementsAre("out.txt"));
}

TEST(AtomicFileWriterTest, AbandonedWriterLeavesPreviousVersionAndNoTemporary) {
  const auto dir = dropd::testing::ScratchDir();
  const auto target = dropd::testing::WriteFile(dir / "out.txt", "old\n");
  try {
    AtomicFileWriter writer(target);
    writer.Write("new but incomplete");
    throw std::runtime_error("simulated failure while writing");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadAll(target), "old\n");
  EXPECT_THAT(FolderEntries(dir), ElementsAre("out.txt"));
}

TEST(AtomicFileWriterTest, CommitReplacesExistingFile) {
  const auto dir = dropd::testing::ScratchDir();
  const auto target = dropd::testing::WriteFile(dir / "out.txt", "old\n");
  WriteFileAtomically(target, "new\n");
  EXPECT_EQ(ReadAll(target), "new\n");
  EXPECT_THAT(FolderEntries(dir), ElementsAre("out.txt"));
}

TEST(AtomicFileWriterTest, MissingFolderIsAnInputErrorNamingTheTarget) {
  const auto dir = dropd::testing::ScratchDir();
  const auto target = dir / "no_such_folder" / "out.txt";
  const std::string message =
      dropd::testing::ErrorMessage<InputError>([&] { AtomicFileWriter writer(target); });
  EXPECT_THAT(message, HasSubstr(target.string()));
  EXPECT_THAT(message, HasSubstr("does not exist"));
  EXPECT_THROW(WriteFileAtomically(dir, "x"), InputError);  // a folder is not a file
}

TEST(AtomicFileWriterTest, BinaryContentIsPreserved) {
  const auto dir = dropd::testing::ScratchDir();
  const std::string bytes("a\0b\r\nc", 6);
  WriteFileAtomically(dir / "bin.dat", bytes, /*binary=*/true);
  std::ifstream in(dir / "bin.dat", std::ios::binary);
  const std::string read((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(read, bytes);
}

}  // namespace
}  // namespace dropd::io
