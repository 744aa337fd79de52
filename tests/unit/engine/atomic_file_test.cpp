// The one durable write of the solver's outputs and the engine's attempt records: its errors surface with
// the path, the step and strerror, and a failed write leaves the old file and no temporary file behind.
#include "solver/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/tools/small_filesystem.hpp"

namespace fs = std::filesystem;
using fsidoe::io::is_no_space;
using fsidoe::io::write_atomically;
using fsidoe::testing_tools::SmallFilesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const auto path = fs::path(testing::TempDir()) / ("atomic-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(path);
  fs::create_directories(path);
  return path;
}

std::vector<std::string> entries(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

std::string temporary_of(const fs::path& path) {
  return path.string() + ".tmp." + std::to_string(::getpid());
}

}  // namespace

TEST(WriteAtomically, ReplacesTheFileWhole) {
  const auto dir = scratch("replace");
  write_atomically(dir / "result.json", "first\n");
  write_atomically(dir / "result.json", "second\n");
  EXPECT_EQ(read_text(dir / "result.json"), "second\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"result.json"});
  fs::remove_all(dir);
}

TEST(WriteAtomically, ANonexistentDirectoryIsReportedWithThePath) {
  const auto dir = scratch("missing");
  const auto path = dir / "gone" / "result.json";
  try {
    write_atomically(path, "x");
    FAIL() << "no error";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::no_such_file_or_directory);
    EXPECT_EQ(std::string(e.what()), "cannot write " + path.string() + " (create " + temporary_of(path) +
                                         "): No such file or directory");
  }
  fs::remove_all(dir);
}

TEST(WriteAtomically, AReadOnlyDeviceIsReported) {
  const auto dir = scratch("read-only");
  SmallFilesystem device(dir / "ro", 64 << 10, /*read_only=*/true);
  const auto path = dir / "ro" / "attempt-1.exit";
  try {
    write_atomically(path, "exit 0\n");
    FAIL() << "no error";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::read_only_file_system);
    EXPECT_FALSE(is_no_space(e.code()));
    EXPECT_EQ(std::string(e.what()), "cannot write " + path.string() + " (create " + temporary_of(path) +
                                         "): Read-only file system");
  }
}

TEST(WriteAtomically, AFullDeviceIsReportedAsNoSpaceAndKeepsTheOldFileWithoutATemporaryOne) {
  const auto dir = scratch("full");
  const auto disk = dir / "disk";
  SmallFilesystem device(disk, 64 << 10);
  const auto path = disk / "history.csv";
  write_atomically(path, "old\n");
  try {
    write_atomically(path, std::string(128 << 10, 'x'));  // twice the device
    FAIL() << "no error";
  } catch (const std::system_error& e) {
    EXPECT_TRUE(is_no_space(e.code()));
    EXPECT_EQ(std::string(e.what()), "cannot write " + path.string() + " (write to " + temporary_of(path) +
                                         "): No space left on device");
  }
  EXPECT_EQ(read_text(path), "old\n");
  EXPECT_EQ(entries(disk), std::vector<std::string>{"history.csv"});
}

TEST(IsNoSpace, FullDevicesAndQuotasOnly) {
  EXPECT_TRUE(is_no_space(std::make_error_code(std::errc::no_space_on_device)));
  EXPECT_TRUE(is_no_space(std::error_code(EDQUOT, std::generic_category())));
  EXPECT_FALSE(is_no_space(std::make_error_code(std::errc::permission_denied)));
}
