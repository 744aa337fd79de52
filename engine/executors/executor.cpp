#include "engine/executors/executor.hpp"

#include <fstream>

namespace fsidoe::executors {

std::optional<ExitStatus> read_exit_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string kind;
  int value = 0;
  if (!(in >> kind >> value)) return std::nullopt;
  ExitStatus status;
  if (kind == "exit")
    status.exit_code = value;
  else
    status.signal = value;
  return status;
}

}  // namespace fsidoe::executors
