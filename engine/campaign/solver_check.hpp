// The solver validates its own settings (`SOLVER --check POINT.json`: exit 0 valid, 2 invalid with one
// "PATH: message" line per issue): one implementation of those rules, which `fsidoe run` and
// POST /api/campaigns both ask before anything is stored.
#pragma once

#include <string>
#include <vector>

#include "engine/campaign/campaign.hpp"
#include "engine/doe/design.hpp"

namespace fsidoe::campaign {

// The solver's issues with the campaign's settings, checked on the point file of `point`; their paths
// name the campaign (/solver/...), not the point file. Throws std::runtime_error when the check cannot
// be made: the solver cannot be executed, or it ends otherwise than with 0 or 2.
std::vector<Issue> solver_settings_issues(const Campaign& campaign, const doe::DesignPoint& point,
                                          const std::vector<std::string>& solver);

}  // namespace fsidoe::campaign
