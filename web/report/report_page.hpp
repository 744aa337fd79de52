// `fsidoe report`'s page: the engine's report data (engine/analysis/report_data.hpp) rendered into one
// self-contained HTML file. Presentation only, beside the dashboard whose plot builders it shares
// (web/static/plots.js); it computes nothing.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace fsidoe::web {

// Where the page's parts are read from.
struct ReportAssets {
  std::filesystem::path report_dir;  // report.html, report.css, report.js
  std::filesystem::path static_dir;  // the dashboard's plots.js and style.css
  std::filesystem::path vendor_dir;  // plotly.min.js
};

// Those of fsidoe's data directory (engine/install/data_dir.hpp: web/report, web/static, web/vendor), where
// the server serves the dashboard from too. std::runtime_error when the directory is not there.
ReportAssets installed_assets();

// The whole page. Its scripts (Plotly, plots.js, report.js) are data: URIs and the data is a JSON block
// with every '<' escaped, so that nothing in it can end its element; the page refers to nothing outside
// itself, and its Content-Security-Policy forbids any fetch. std::runtime_error naming an asset that
// cannot be read.
std::string render_report(const nlohmann::json& data, const ReportAssets& assets = installed_assets());

}  // namespace fsidoe::web
