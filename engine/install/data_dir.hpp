// Where fsidoe's data lies (the dashboard, Plotly, the report's page, the example campaigns): share/fsidoe
// beside the bin/ of the running binary, in an installation and in the build tree alike, or where the
// environment variable FSIDOE_DATA_DIR says (docs/architecture.md, "Installation"). No path of the source
// or build tree is compiled in, so an installed tree can be moved.
#pragma once

#include <filesystem>

namespace fsidoe::install {

inline constexpr const char* kDataDirVariable = "FSIDOE_DATA_DIR";

// The data directory for a binary at `executable` (a real path, as /proc/self/exe gives it) and the value
// of FSIDOE_DATA_DIR (nullptr or empty: unset, use EXECUTABLE/../../share/fsidoe). Throws
// std::runtime_error when it is not a directory that holds web/: naming FSIDOE_DATA_DIR when that chose
// it, else the directory looked for.
std::filesystem::path data_dir(const char* variable, const std::filesystem::path& executable);

// The same for this process: FSIDOE_DATA_DIR of its environment and /proc/self/exe.
std::filesystem::path data_dir();

}  // namespace fsidoe::install
