#include "engine/install/data_dir.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

namespace fsidoe::install {

namespace fs = std::filesystem;

namespace {

bool holds_data(const fs::path& dir) {
  std::error_code error;
  return fs::is_directory(dir / "web", error);
}

}  // namespace

fs::path data_dir(const char* variable, const fs::path& executable) {
  if (variable != nullptr && *variable != '\0') {
    const fs::path dir = fs::absolute(variable);
    if (!holds_data(dir))
      throw std::runtime_error(std::string(kDataDirVariable) + "=" + variable +
                               " is not fsidoe's data directory (no " + (dir / "web").string() +
                               "): unset it, or name the share/fsidoe of an installation");
    return dir;
  }
  const fs::path dir = executable.parent_path().parent_path() / "share" / "fsidoe";
  if (!holds_data(dir))
    throw std::runtime_error("fsidoe's data directory " + dir.string() +
                             " (share/fsidoe beside the bin/ of " + executable.string() +
                             ") has no web/: reinstall fsidoe, or set " + kDataDirVariable);
  return dir;
}

fs::path data_dir() { return data_dir(std::getenv(kDataDirVariable), fs::read_symlink("/proc/self/exe")); }

}  // namespace fsidoe::install
