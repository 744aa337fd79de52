// The REST API's JSON bodies, built from the store. No HTTP here (server.cpp maps requests and errors
// onto cpp-httplib), so the views are plain functions over a store connection.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "store/store.hpp"

namespace fsidoe::web {

// A request the API refuses: the HTTP status, what is wrong, and where. `path` is a JSON pointer into
// the request body (/points/0/St), a query parameter (?state), a header (Last-Event-ID) or, for an
// unknown resource, the URL path.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message, std::string path)
      : std::runtime_error(message), status_(status), path_(std::move(path)) {}
  int status() const { return status_; }
  const std::string& path() const { return path_; }
  nlohmann::json body() const { return {{"error", what()}, {"path", path_}}; }

 private:
  int status_;
  std::string path_;
};

namespace api {

nlohmann::json campaigns(store::Store& store);
// Spec, counts per state, ETA, and the newest event id (a dashboard subscribes to /api/events after it).
nlohmann::json campaign(store::Store& store, const std::string& name);
// Empty filters select everything; an unknown state or role is a 400 naming the parameter.
nlohmann::json points(store::Store& store, const std::string& name, const std::string& state,
                      const std::string& role);
// The point with every attempt (stderr tail included) and its result.
nlohmann::json point(store::Store& store, const std::string& name, const std::string& label);
// The solver's history.csv as named columns of numbers.
nlohmann::json history(store::Store& store, const std::string& name, const std::string& label);

// The id the event stream resumes after: from Last-Event-ID (a reconnecting EventSource) over ?after;
// neither: the newest event, so that only new ones follow.
store::Id resume_after(store::Store& store, const std::string& last_event_id, const std::string& after);
// One server-sent event: id, event kind, and the payload with the campaign's name as data.
std::string sse_event(const store::EventRow& event, const std::string& campaign);

nlohmann::json openapi();

}  // namespace api
}  // namespace fsidoe::web
