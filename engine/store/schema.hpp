// The store's schema as a list of migrations: migration i brings a store from version i to i + 1.
#pragma once

#include <string>
#include <vector>

namespace fsidoe::store {

const std::vector<std::string>& migrations();

}  // namespace fsidoe::store
