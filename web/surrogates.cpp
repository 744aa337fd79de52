#include "web/surrogates.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <set>

#include "surrogates/ensemble.hpp"
#include "surrogates/power_law.hpp"
#include "web/prediction_request.hpp"

namespace fsidoe::web {
namespace {

using nlohmann::json;
namespace sg = fsidoe::surrogates;

sg::Weighting weighting_from(const std::string& name) {
  if (name == "best_press") return sg::Weighting::best_press;
  if (name == "inverse_variance") return sg::Weighting::inverse_variance;
  return sg::Weighting::pws;
}

struct Training {
  std::vector<std::string> labels;
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
};

std::string surrogate_path(const std::string& campaign, const std::string& objective) {
  return "/api/campaigns/" + campaign + "/surrogates/" + objective;
}

json summary_of(const sg::Ensemble& e, const std::vector<std::string>& training, double fit_s) {
  json members = json::array();
  for (std::size_t i = 0; i < e.size(); ++i)
    members.push_back({{"name", e.member(i).name()},
                       {"press", e.press()[static_cast<Eigen::Index>(i)]},
                       {"weight", e.weights()[static_cast<Eigen::Index>(i)]}});
  return {{"training", training},
          {"points", training.size()},
          {"members", members},
          {"ensemble_press", e.ensemble_press() ? json(*e.ensemble_press()) : json()},
          {"fit_s", fit_s}};
}

// A JSON array of numbers in their shortest round-trip form; what JSON cannot carry (NaN, inf) as null.
template <class Vector>
void append_numbers(std::string& out, const Vector& values) {
  out += '[';
  char buffer[32];
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    if (!std::isfinite(values[i])) {
      out += "null";
      continue;
    }
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, values[i]).ptr;
    out.append(buffer, end);
  }
  out += ']';
}

}  // namespace

struct SurrogateService::Known {
  store::CampaignRow row;
  campaign::Campaign campaign;
  sg::UnitBox box;
  sg::EnsembleOptions options;
};

struct SurrogateService::Model {
  int version = 0;
  double created_at = 0;
  std::vector<std::string> training;  // the done training points it was fitted on, in id order
  json summary;
  sg::Ensemble ensemble;
};

SurrogateService::~SurrogateService() = default;

void SurrogateService::require_objective(const Known& k, const std::string& objective) {
  const auto& objectives = k.campaign.objectives;
  if (std::find(objectives.begin(), objectives.end(), objective) != objectives.end()) return;
  std::string names;
  for (const auto& o : objectives) names += (names.empty() ? "" : ", ") + o;
  throw ApiError(404,
                 "campaign \"" + k.row.name + "\" has no objective \"" + objective + "\" (" + names + ")",
                 surrogate_path(k.row.name, objective));
}

std::shared_ptr<const SurrogateService::Known> SurrogateService::known(store::Store& reader,
                                                                       const std::string& name) {
  {
    // By name, without a query: campaigns are never deleted and a name keeps its definition.
    std::lock_guard<std::mutex> lock(cache_mutex_);
    const auto it = campaigns_.find(name);
    if (it != campaigns_.end()) return it->second;
  }
  const auto row = reader.find_campaign(name);
  if (!row) throw ApiError(404, "no campaign \"" + name + "\"", "/api/campaigns/" + name);
  const auto c = campaign::parse(row->spec);
  Eigen::VectorXd lower(static_cast<Eigen::Index>(c.variables.size())), upper(lower.size());
  for (std::size_t j = 0; j < c.variables.size(); ++j) {
    lower[static_cast<Eigen::Index>(j)] = c.variables[j].scaled_min();
    upper[static_cast<Eigen::Index>(j)] = c.variables[j].scaled_max();
  }
  sg::EnsembleOptions options;
  options.members = c.surrogates.members;
  options.weighting = weighting_from(c.surrogates.weighting);
  options.best = static_cast<std::size_t>(c.surrogates.best.value_or(0));
  auto known = std::make_shared<const Known>(Known{*row, c, sg::UnitBox(lower, upper), options});
  std::lock_guard<std::mutex> lock(cache_mutex_);
  return campaigns_.emplace(name, known).first->second;
}

// The done training points with one objective, as the ensemble takes them.
static Training training_set(store::Store& reader, const campaign::Campaign& c, store::Id campaign_id,
                             const std::string& objective) {
  const auto rows = reader.training_results(campaign_id);
  Training t;
  t.X.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(c.variables.size()));
  t.y.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < c.variables.size(); ++j)
      t.X(row, static_cast<Eigen::Index>(j)) = rows[i].scaled.at(c.variables[j].name).get<double>();
    t.y[row] = rows[i].objectives.at(objective).get<double>();
    t.labels.push_back(rows[i].label);
  }
  return t;
}

std::shared_ptr<const SurrogateService::Model> SurrogateService::model(store::Store& reader, const Known& k,
                                                                       const std::string& objective) {
  require_objective(k, objective);
  const auto training = reader.training_labels(k.row.id);
  const auto key = std::make_pair(k.row.id, objective);
  const auto cached = [&]() -> std::shared_ptr<const Model> {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    const auto it = models_.find(key);
    return it != models_.end() && it->second->training == training ? it->second : nullptr;
  };
  if (auto m = cached()) return m;
  std::lock_guard<std::mutex> fitting(fit_mutex_);
  if (auto m = cached()) return m;  // fitted by the request this one waited for
  return fit(reader, k, objective, training);
}

// Under fit_mutex_: the newest stored version if it was fitted on these very points (another server, or
// this one before a restart), else a new fit stored as the next version.
std::shared_ptr<const SurrogateService::Model> SurrogateService::fit(
    store::Store& reader, const Known& k, const std::string& objective,
    const std::vector<std::string>& training) {
  auto model = std::make_shared<Model>();
  bool reused = false;
  if (const auto newest = reader.latest_surrogate(k.row.id, objective);
      newest && newest->summary.value("training", json::array()) == json(training)) {
    model->version = newest->version;
    model->ensemble = sg::Ensemble::from_json(json::parse(newest->model));
    model->summary = newest->summary;
    model->created_at = newest->created_at;
    reused = true;
  }
  if (!reused) {
    const auto data = training_set(reader, k.campaign, k.row.id, objective);
    if (data.labels != training)  // points finished meanwhile: fit what is there now
      return fit(reader, k, objective, data.labels);
    const auto where = surrogate_path(k.row.name, objective);
    if (data.labels.empty())
      throw ApiError(409, "no training point of \"" + k.row.name + "\" is done yet", where);
    const auto begin = std::chrono::steady_clock::now();
    try {
      model->ensemble = sg::Ensemble::fit(data.X, data.y, k.box, k.options);
    } catch (const std::exception& e) {
      throw ApiError(409,
                     "cannot fit \"" + objective + "\" on the " + std::to_string(data.labels.size()) +
                         " done training points yet: " + e.what(),
                     where);
    }
    const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    model->summary = summary_of(model->ensemble, training, fit_s);
    model->created_at = store::now_seconds();
    store::Store writer(db_);
    model->version = writer.add_surrogate(k.row.id, objective, model->ensemble.to_json().dump(),
                                          model->summary, model->created_at);
  }
  model->training = training;
  std::lock_guard<std::mutex> lock(cache_mutex_);
  models_[{k.row.id, objective}] = model;
  return model;
}

json SurrogateService::list(store::Store& reader, const std::string& name, const std::string& only) {
  const auto k = known(reader, name);
  if (!only.empty()) require_objective(*k, only);
  json objectives = json::array();
  for (const auto& objective : k->campaign.objectives) {
    if (!only.empty() && objective != only) continue;
    json entry = {{"objective", objective}};
    try {
      const auto m = model(reader, *k, objective);
      entry["version"] = m->version;
      entry["created_at"] = m->created_at;
      for (const auto& [key, value] : m->summary.items()) entry[key] = value;
    } catch (const ApiError& e) {
      entry["version"] = nullptr;  // not fitted yet: say why, the other objectives may be
      entry["error"] = e.what();
    }
    json versions = json::array();
    for (const auto& v : reader.surrogates(k->row.id, objective))
      versions.push_back(
          {{"version", v.version}, {"created_at", v.created_at}, {"points", v.summary["points"]}});
    entry["versions"] = versions;
    objectives.push_back(entry);
  }
  return {{"campaign", k->row.name}, {"surrogates", objectives}};
}

void SurrogateService::refit_finished(store::Store& reader, store::Id& cursor) {
  std::set<store::Id> touched;
  for (auto batch = reader.events_after(cursor, 1000); !batch.empty();
       batch = reader.events_after(cursor, 1000))
    for (const auto& event : batch) {
      cursor = event.id;
      if (event.kind == store::EventKind::point_state && event.campaign_id &&
          event.payload.value("state", "") != store::to_string(store::PointState::running))
        touched.insert(*event.campaign_id);
    }
  if (touched.empty()) return;
  for (const auto& c : reader.campaigns()) {
    if (!touched.count(c.id)) continue;
    if (reader.unfinished_training(c.id) == 0)
      list(reader, c.name, "");  // fits what changed; errors stay in the list
  }
}

std::string SurrogateService::predict(store::Store& reader, const std::string& name,
                                      const std::string& objective, const std::string& body) {
  const auto k = known(reader, name);
  require_objective(*k, objective);
  auto request = read_prediction_request(body, k->campaign.variables, kMaxPredictPoints);
  const auto m = model(reader, *k, objective);
  const auto prediction = m->ensemble.predict(request.X);
  // The answer is written as text: up to 100 000 points times (2 + members) numbers through a json tree
  // (allocation, grisu2, destruction) took longer than the prediction itself.
  std::string out = json{{"campaign", k->row.name},
                         {"objective", objective},
                         {"version", m->version},
                         {"points", request.X.rows()},
                         {"extrapolation", std::move(request.extrapolation)}}
                        .dump();
  out.pop_back();  // the closing brace: the arrays follow
  out.reserve(out.size() + (2 + m->ensemble.size()) * static_cast<std::size_t>(request.X.rows()) * 24);
  out += ",\"mean\":";
  append_numbers(out, prediction.mean);
  out += ",\"uncertainty\":";
  append_numbers(out, prediction.uncertainty);
  out += ",\"members\":{";
  for (std::size_t i = 0; i < m->ensemble.size(); ++i) {
    out += (i ? "," : "") + json(m->ensemble.member(i).name()).dump() + ":";
    append_numbers(out, prediction.members.col(static_cast<Eigen::Index>(i)));
  }
  return out + "}}";
}

json SurrogateService::scaling(store::Store& reader, const std::string& name) {
  const auto k = known(reader, name);
  std::vector<double> gamma_thrust, thrust, pi1, st, gamma_fsi, n_fsi;
  json thrust_points = json::array(), coupling_points = json::array();
  for (const auto& p : reader.points(k->row.id)) {
    const auto r = reader.result(p.id);
    if (!r) continue;
    const auto number = [](const json& object, const char* key) {
      const auto it = object.find(key);
      return it != object.end() && it->is_number() ? it->get<double>() : std::nan("");
    };
    const double g = number(r->nondim, "gamma_thrust"), ct = number(r->objectives, "thrust");
    const double p1 = number(r->nondim, "Pi1"), s = number(r->nondim, "St");
    const double gf = number(r->nondim, "gamma_fsi"), nf = number(r->objectives, "n_fsi");
    if (std::isfinite(g) && std::isfinite(ct) && std::isfinite(p1) && std::isfinite(s)) {
      gamma_thrust.push_back(g), thrust.push_back(ct), pi1.push_back(p1), st.push_back(s);
      thrust_points.push_back(
          {{"id", p.label}, {"role", store::to_string(p.role)}, {"gamma_thrust", g}, {"y", ct / (p1 * s)}});
    }
    if (std::isfinite(gf) && std::isfinite(nf)) {
      gamma_fsi.push_back(gf), n_fsi.push_back(nf);
      coupling_points.push_back(
          {{"id", p.label}, {"role", store::to_string(p.role)}, {"gamma_fsi", gf}, {"y", nf}});
    }
  }
  const auto vector = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  // A law with too few usable points is null with the reason; the points are there either way.
  const auto law = [](auto fit) -> std::pair<json, json> {
    try {
      return {fit().to_json(), json()};
    } catch (const std::invalid_argument& e) {
      return {json(), e.what()};
    }
  };
  const auto [thrust_fit, thrust_error] =
      law([&] { return sg::fit_thrust_law(vector(gamma_thrust), vector(thrust), vector(pi1), vector(st)); });
  const auto [coupling_fit, coupling_error] =
      law([&] { return sg::fit_coupling_law(vector(gamma_fsi), vector(n_fsi)); });
  return {{"campaign", k->row.name},
          {"thrust",
           {{"law", "<C_T>/(Pi1 St) = a gamma_thrust^b"},
            {"fit", thrust_fit},
            {"error", thrust_error},
            {"published", {{"coefficient", std::pow(10.0, 2.26)}, {"exponent", 1.28}}},
            {"points", thrust_points}}},
          {"coupling",
           {{"law", "<N_FSI> = a gamma_FSI^b"},
            {"fit", coupling_fit},
            {"error", coupling_error},
            {"points", coupling_points}}}};
}

}  // namespace fsidoe::web
