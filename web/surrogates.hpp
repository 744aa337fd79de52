// The campaign's surrogates over HTTP: WAS ensembles (fsidoe_surrogates) fitted on the done training
// points when asked for, each fit a new version in the store's `surrogates` table, kept in memory for fast
// predictions; and the scaling-law fits. No HTTP here: errors are ApiErrors.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "engine/store/store.hpp"
#include "web/api.hpp"

namespace fsidoe::web {

class SurrogateService {
 public:
  explicit SurrogateService(std::string db) : db_(std::move(db)) {}
  ~SurrogateService();

  // GET …/surrogates: per objective the current version (fitted now if the training set changed since
  // the last fit), its members' PRESS and weights, and every stored version. A non-empty `only` names the
  // one objective to list (and fit), 404 when the campaign has no such objective.
  nlohmann::json list(store::Store& reader, const std::string& campaign, const std::string& only);
  // POST …/surrogates/{objective}/predict with {"points": [{variable: value, ...}, ...]}: mean,
  // uncertainty and each member's value per point, points outside the design box flagged.
  // The answer comes as JSON text, written without a json tree (see surrogates.cpp).
  std::string predict(store::Store& reader, const std::string& campaign, const std::string& objective,
                      const std::string& body);
  // GET …/scaling: <C_T>/(Π1·St) against γ_thrust and <N_FSI> against γ_FSI, with the points behind them.
  nlohmann::json scaling(store::Store& reader, const std::string& campaign);

  // Fits the surrogates of campaigns whose training points have all finished since `cursor` (an event id,
  // moved on): the automatic fit once a campaign's training is done, and again after points are added
  // or retried. The server calls it from a thread of its own.
  void refit_finished(store::Store& reader, store::Id& cursor);

  static constexpr std::size_t kMaxPredictPoints = 100000;

 private:
  struct Model;
  struct Known;  // a campaign parsed once: its spec never changes under its name
  std::shared_ptr<const Known> known(store::Store& reader, const std::string& name);
  static void require_objective(const Known& campaign, const std::string& objective);
  std::shared_ptr<const Model> model(store::Store& reader, const Known& campaign,
                                     const std::string& objective);
  std::shared_ptr<const Model> fit(store::Store& reader, const Known& campaign, const std::string& objective,
                                   const std::vector<std::string>& training);

  std::string db_;
  std::mutex cache_mutex_;  // the maps below; held for lookups only
  std::mutex fit_mutex_;    // one fit at a time: a second request for the same model waits for the first
  std::map<std::string, std::shared_ptr<const Known>> campaigns_;  // by name
  std::map<std::pair<store::Id, std::string>, std::shared_ptr<const Model>> models_;
};

}  // namespace fsidoe::web
