// The dashboard's files: request paths mapped onto a directory without ever leaving it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace fsidoe::web {

// The file under `root` that the URL path `relative` (already percent-decoded, without the mount
// prefix) names, or nothing: for "..", ".", empty or hidden segments, backslashes, NUL bytes,
// directories, missing files, and symbolic links that lead out of `root`.
std::optional<std::filesystem::path> resolve_static(const std::filesystem::path& root,
                                                    const std::string& relative);

// The Content-Type for a file name, by extension (application/octet-stream when unknown).
std::string content_type(const std::filesystem::path& file);

}  // namespace fsidoe::web
