// The body of POST .../surrogates/{objective}/predict, {"points": [{variable: value, ...}, ...]}, read
// straight into the design matrix through nlohmann's SAX interface: for 100 000 points a json tree (its
// allocation, lookups and destruction) cost more than the prediction itself.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/campaign/campaign.hpp"

namespace fsidoe::web {

struct PredictionRequest {
  Eigen::MatrixXd X;                                       // one row per point, scaled coordinates
  nlohmann::json extrapolation = nlohmann::json::array();  // {"point": i, "variables": [...]} outside the box
};

// Throws an ApiError (400) naming the first problem a reader of the whole document would name: malformed
// JSON; then a body that is not an object; an unknown member (alphabetically first, as JSON objects are
// read); a missing or malformed "points" (not an array, or not 1 to `max_points` entries); then the first bad
// point: not an object, an unknown variable (alphabetically first), then its variables in the campaign's
// order: missing, not a number, not > 0 when log-scaled. Values outside the bounds are flagged, not refused.
PredictionRequest read_prediction_request(const std::string& body,
                                          const std::vector<campaign::Variable>& variables,
                                          std::size_t max_points);

}  // namespace fsidoe::web
