#include "web/static_files.hpp"

#include <algorithm>
#include <map>
#include <system_error>

namespace fsidoe::web {

namespace fs = std::filesystem;

std::optional<fs::path> resolve_static(const fs::path& root, const std::string& relative) {
  if (relative.empty() || relative.find('\0') != std::string::npos ||
      relative.find('\\') != std::string::npos || relative.front() == '/')
    return std::nullopt;
  fs::path joined = root;
  size_t start = 0;
  while (start <= relative.size()) {
    const size_t slash = std::min(relative.find('/', start), relative.size());
    const std::string segment = relative.substr(start, slash - start);
    // Hidden names too: nothing like .git or an editor's swap file is part of the dashboard.
    if (segment.empty() || segment.front() == '.') return std::nullopt;
    joined /= segment;
    start = slash + 1;
  }
  // Segments alone cannot climb out; a symbolic link inside root still could, so compare real paths.
  std::error_code error;
  const fs::path real_root = fs::canonical(root, error);
  if (error) return std::nullopt;
  const fs::path real = fs::canonical(joined, error);
  if (error || !fs::is_regular_file(real, error)) return std::nullopt;
  const auto mismatch = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
  if (mismatch.first != real_root.end()) return std::nullopt;
  return real;
}

std::string content_type(const fs::path& file) {
  static const std::map<std::string, std::string> types = {{".html", "text/html; charset=utf-8"},
                                                           {".js", "text/javascript; charset=utf-8"},
                                                           {".mjs", "text/javascript; charset=utf-8"},
                                                           {".css", "text/css; charset=utf-8"},
                                                           {".json", "application/json"},
                                                           {".svg", "image/svg+xml"},
                                                           {".png", "image/png"},
                                                           {".ico", "image/x-icon"}};
  const auto it = types.find(file.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace fsidoe::web
