// The OpenAPI 3 description of what server.cpp serves; tests/unit/web checks it lists every route.
#include <nlohmann/json.hpp>

#include "web/api.hpp"

namespace fsidoe::web::api {

nlohmann::json openapi() {
  static const nlohmann::json document = nlohmann::json::parse(R"json({
  "openapi": "3.0.3",
  "info": {"title": "fsidoe", "version": "1",
           "description": "Campaigns, their points and results, and a live event feed. JSON everywhere; every error is {\"error\": message, \"path\": where} with a 4xx status, path being a JSON pointer into the body, a query parameter (?state), a header (Last-Event-ID) or the URL path of an unknown resource."},
  "servers": [{"url": "/"}],
  "paths": {
    "/api/openapi.json": {"get": {"summary": "this document",
      "responses": {"200": {"description": "OpenAPI 3 document", "content": {"application/json": {}}}}}},
    "/api/campaigns": {"get": {"summary": "every campaign with its counts per state",
      "responses": {"200": {"description": "campaigns", "content": {"application/json": {"schema": {
        "type": "object", "required": ["campaigns"],
        "properties": {"campaigns": {"type": "array", "items": {"$ref": "#/components/schemas/CampaignSummary"}}}}}}}}}},
    "/api/campaigns/{name}": {"get": {"summary": "one campaign: spec, counts, ETA",
      "parameters": [{"$ref": "#/components/parameters/name"}],
      "responses": {"200": {"description": "the campaign", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Campaign"}}}},
                    "404": {"$ref": "#/components/responses/NotFound"}}}},
    "/api/campaigns/{name}/points": {"get": {"summary": "the campaign's points, optionally filtered",
      "parameters": [{"$ref": "#/components/parameters/name"},
        {"name": "state", "in": "query", "schema": {"$ref": "#/components/schemas/PointState"}},
        {"name": "role", "in": "query", "schema": {"type": "string", "enum": ["train", "test", "infill"]}}],
      "responses": {"200": {"description": "points", "content": {"application/json": {"schema": {
        "type": "object", "required": ["campaign", "points"],
        "properties": {"campaign": {"type": "string"}, "points": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}}}}}}},
                    "400": {"$ref": "#/components/responses/BadRequest"},
                    "404": {"$ref": "#/components/responses/NotFound"}}}},
    "/api/campaigns/{name}/points/{id}": {"get": {"summary": "one point with every attempt and its result",
      "parameters": [{"$ref": "#/components/parameters/name"}, {"$ref": "#/components/parameters/id"}],
      "responses": {"200": {"description": "the point", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/PointDetail"}}}},
                    "404": {"$ref": "#/components/responses/NotFound"}}}},
    "/api/campaigns/{name}/points/{id}/history": {"get": {"summary": "the solver's time histories (history.csv) as columns",
      "parameters": [{"$ref": "#/components/parameters/name"}, {"$ref": "#/components/parameters/id"}],
      "responses": {"200": {"description": "columns by name (t, C_T, C_L, tip deflection, bending, twist, n_fsi); values that are not finite numbers are null",
        "content": {"application/json": {"schema": {"type": "object", "required": ["campaign", "point", "names", "rows", "columns"],
          "properties": {"campaign": {"type": "string"}, "point": {"type": "string"},
            "names": {"type": "array", "items": {"type": "string"}}, "rows": {"type": "integer"},
            "columns": {"type": "object", "additionalProperties": {"type": "array", "items": {"type": "number", "nullable": true}}}}}}}},
                    "404": {"$ref": "#/components/responses/NotFound"}}}},
    "/api/events": {"get": {"summary": "server-sent events from the store: point_state, progress, campaign_created, campaign_state",
      "description": "Each event has an id, the event kind as its event name, and as data the stored payload with id, kind, at and campaign added. A stream ends after a while (the server's event_stream_s); EventSource reconnects and resumes after Last-Event-ID. Without Last-Event-ID or ?after only new events follow. At most half the server's threads stream at once; beyond that 503.",
      "parameters": [
        {"name": "Last-Event-ID", "in": "header", "schema": {"type": "integer", "minimum": 0}, "description": "resume after this event (takes precedence over after)"},
        {"name": "after", "in": "query", "schema": {"type": "integer", "minimum": 0}, "description": "resume after this event id (e.g. a campaign's last_event)"},
        {"name": "campaign", "in": "query", "schema": {"type": "string"}, "description": "only this campaign's events"}],
      "responses": {"200": {"description": "an event stream", "content": {"text/event-stream": {"schema": {"type": "string"}}}},
                    "400": {"$ref": "#/components/responses/BadRequest"},
                    "404": {"$ref": "#/components/responses/NotFound"},
                    "503": {"description": "too many open event streams", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}}}}},
    "/": {"get": {"summary": "the dashboard (index.html); other static files under /{file}, Plotly under /vendor/{file}",
      "responses": {"200": {"description": "HTML", "content": {"text/html": {}}}}}}
  },
  "components": {
    "parameters": {
      "name": {"name": "name", "in": "path", "required": true, "schema": {"type": "string"}},
      "id": {"name": "id", "in": "path", "required": true, "schema": {"type": "string"}, "example": "p0001"}},
    "responses": {
      "BadRequest": {"description": "bad input, naming where", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "NotFound": {"description": "unknown campaign, point or endpoint", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}}},
    "schemas": {
      "Error": {"type": "object", "required": ["error", "path"],
        "properties": {"error": {"type": "string"}, "path": {"type": "string"}}},
      "PointState": {"type": "string", "enum": ["pending", "running", "done", "failed", "timeout", "cancelled"]},
      "Counts": {"type": "object", "required": ["total", "pending", "running", "done", "failed", "timeout", "cancelled"],
        "properties": {"total": {"type": "integer"}, "pending": {"type": "integer"}, "running": {"type": "integer"},
          "done": {"type": "integer"}, "failed": {"type": "integer"}, "timeout": {"type": "integer"}, "cancelled": {"type": "integer"}}},
      "CampaignSummary": {"type": "object", "required": ["name", "state", "created_at", "counts"],
        "properties": {"name": {"type": "string"}, "state": {"type": "string", "enum": ["active", "cancelled"]},
          "created_at": {"type": "number"}, "counts": {"$ref": "#/components/schemas/Counts"}}},
      "Campaign": {"type": "object", "required": ["name", "state", "created_at", "spec", "counts", "eta_s", "mean_wall_s", "last_event"],
        "properties": {"name": {"type": "string"}, "state": {"type": "string", "enum": ["active", "cancelled"]},
          "created_at": {"type": "number"}, "spec": {"type": "object", "description": "the normalized campaign"},
          "counts": {"$ref": "#/components/schemas/Counts"},
          "eta_s": {"type": "number", "nullable": true, "description": "seconds left at the mean wall time so far; null before any point finished or when cancelled"},
          "mean_wall_s": {"type": "number", "nullable": true},
          "last_event": {"type": "integer", "description": "the newest event id: subscribe with /api/events?after=last_event"}}},
      "Point": {"type": "object", "required": ["id", "role", "origin", "state", "attempts", "scaled", "physical", "nondim", "objectives", "wall_s", "progress"],
        "properties": {"id": {"type": "string"}, "role": {"type": "string", "enum": ["train", "test", "infill"]},
          "origin": {"type": "string"}, "state": {"$ref": "#/components/schemas/PointState"}, "attempts": {"type": "integer"},
          "scaled": {"type": "object", "additionalProperties": {"type": "number"}},
          "physical": {"type": "object", "additionalProperties": {"type": "number"}},
          "nondim": {"type": "object", "additionalProperties": {"type": "number"}, "description": "the solver's once done, a priori before"},
          "objectives": {"type": "object", "additionalProperties": {"type": "number"}},
          "wall_s": {"type": "number", "nullable": true},
          "progress": {"type": "object", "nullable": true, "description": "the running attempt's last progress line"}}},
      "Attempt": {"type": "object", "required": ["number", "executor", "host", "pid", "job_id", "outcome", "started_at", "ended_at", "exit_code", "message", "stderr_tail", "progress"],
        "properties": {"number": {"type": "integer"}, "executor": {"type": "string"}, "host": {"type": "string"},
          "pid": {"type": "integer", "nullable": true}, "job_id": {"type": "string", "nullable": true},
          "outcome": {"type": "string", "enum": ["running", "done", "crashed", "diverged", "invalid", "timeout", "cancelled", "lost"]},
          "started_at": {"type": "number"}, "ended_at": {"type": "number", "nullable": true},
          "exit_code": {"type": "integer", "nullable": true}, "message": {"type": "string"},
          "stderr_tail": {"type": "string", "description": "the last 4 KiB of the attempt's stderr"}, "progress": {"type": "object"}}},
      "PointDetail": {"type": "object", "required": ["campaign", "id", "key", "role", "origin", "state", "scaled", "physical", "nondim", "result", "attempts"],
        "properties": {"campaign": {"type": "string"}, "id": {"type": "string"}, "key": {"type": "string"},
          "role": {"type": "string"}, "origin": {"type": "string"}, "state": {"$ref": "#/components/schemas/PointState"},
          "scaled": {"type": "object"}, "physical": {"type": "object"}, "nondim": {"type": "object"},
          "result": {"type": "object", "nullable": true, "properties": {"attempt": {"type": "integer"}, "objectives": {"type": "object"},
            "nondim": {"type": "object"}, "cost": {"type": "object"}, "solver": {"type": "object"}, "wall_s": {"type": "number"}, "history": {"type": "boolean"}}},
          "attempts": {"type": "array", "items": {"$ref": "#/components/schemas/Attempt"}}}}
    }
  }
})json");
  return document;
}

}  // namespace fsidoe::web::api
