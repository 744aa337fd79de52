// fsidoe's data directory: share/fsidoe beside the binary's bin/, or FSIDOE_DATA_DIR; each failure names
// what chose the directory.
#include "engine/install/data_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace fsidoe::install {
namespace {

namespace fs = std::filesystem;

class DataDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "fsidoe-data-dir-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    prefix_ = pattern;
    fs::create_directories(prefix_ / "bin");
    fs::create_directories(prefix_ / "share/fsidoe/web/static");
  }
  void TearDown() override { fs::remove_all(prefix_); }

  std::string message(const char* variable, const fs::path& executable) {
    try {
      data_dir(variable, executable);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path prefix_;
};

TEST_F(DataDir, IsShareFsidoeBesideTheBinarysBin) {
  EXPECT_EQ(data_dir(nullptr, prefix_ / "bin/fsidoe"), prefix_ / "share/fsidoe");
  EXPECT_EQ(data_dir("", prefix_ / "bin/fsidoe"), prefix_ / "share/fsidoe") << "empty is unset";
}

TEST_F(DataDir, TheVariableOverridesIt) {
  fs::create_directories(prefix_ / "elsewhere/web");
  EXPECT_EQ(data_dir((prefix_ / "elsewhere").c_str(), "/nowhere/bin/fsidoe"), prefix_ / "elsewhere");
}

TEST_F(DataDir, AVariableThatPointsNowhereIsNamed) {
  const std::string missing = (prefix_ / "missing").string();
  EXPECT_EQ(message(missing.c_str(), prefix_ / "bin/fsidoe"),
            "FSIDOE_DATA_DIR=" + missing + " is not fsidoe's data directory (no " + missing +
                "/web): unset it, or name the share/fsidoe of an installation");
  // A directory, but not fsidoe's data.
  const std::string bin = (prefix_ / "bin").string();
  EXPECT_EQ(message(bin.c_str(), prefix_ / "bin/fsidoe"),
            "FSIDOE_DATA_DIR=" + bin + " is not fsidoe's data directory (no " + bin +
                "/web): unset it, or name the share/fsidoe of an installation");
}

TEST_F(DataDir, AMissingInstallationIsNamedWithTheBinary) {
  fs::remove_all(prefix_ / "share");
  const std::string prefix = prefix_.string();
  EXPECT_EQ(message(nullptr, prefix_ / "bin/fsidoe"),
            "fsidoe's data directory " + prefix + "/share/fsidoe (share/fsidoe beside the bin/ of " + prefix +
                "/bin/fsidoe) has no web/: reinstall fsidoe, or set FSIDOE_DATA_DIR");
}

}  // namespace
}  // namespace fsidoe::install
