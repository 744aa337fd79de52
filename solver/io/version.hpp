// What every fsidoe binary's --version prints: "fsidoe VERSION (git COMMIT[-dirty])" when built from a git
// checkout, "fsidoe VERSION" otherwise (docs/architecture.md, "Versions").
#pragma once

#include <string>

namespace fsidoe {

std::string version_text();

}  // namespace fsidoe
