#include "solver/io/version.hpp"

// In the build tree, rewritten at every build: only this file recompiles when the commit changes.
#include "fsidoe_version_text.hpp"

namespace fsidoe {

std::string version_text() { return FSIDOE_VERSION_TEXT; }

}  // namespace fsidoe
