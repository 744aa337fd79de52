#include "web/report/report_page.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "engine/install/data_dir.hpp"

namespace fsidoe::web {
namespace {

std::string read_asset(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  if (!(in && content << in.rdbuf()))
    throw std::runtime_error("cannot read " + path.string() + ", a part of the report's page");
  return content.str();
}

std::string base64(const std::string& bytes) {
  static const char* const alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned triple = 0;
    for (std::size_t k = 0; k < 3; ++k)
      triple = triple << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? alphabet[(triple >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

// A classic script from a data: URI: run in order like any <script src>, and no text of its (Plotly's
// strings name w3.org namespaces and map tile servers it never fetches here) reads as part of the page.
std::string script(const std::string& source) {
  return "<script src=\"data:text/javascript;base64," + base64(source) + "\"></script>";
}

std::string escape_html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON safe inside <script>: '<' only occurs in its strings, where \u003c means the same.
std::string embeddable_json(const nlohmann::json& data) {
  const std::string text = data.dump();
  std::string out;
  out.reserve(text.size());
  for (const char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

// The template with each @NAME@ replaced, in one pass: what is put in is never read for markers again.
std::string fill(const std::string& page, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t start = page.find('@', at);
    if (start == std::string::npos) break;
    const std::size_t end = page.find('@', start + 1);
    const auto it =
        end == std::string::npos ? values.end() : values.find(page.substr(start + 1, end - start - 1));
    if (it == values.end()) {  // an '@' of the page itself
      out.append(page, at, start + 1 - at);
      at = start + 1;
      continue;
    }
    out.append(page, at, start - at).append(it->second);
    at = end + 1;
  }
  return out.append(page, at, std::string::npos);
}

}  // namespace

ReportAssets installed_assets() {
  const auto web = install::data_dir() / "web";
  return {web / "report", web / "static", web / "vendor"};
}

std::string render_report(const nlohmann::json& data, const ReportAssets& assets) {
  const std::string style =
      read_asset(assets.static_dir / "style.css") + read_asset(assets.report_dir / "report.css");
  const std::string scripts = script(read_asset(assets.vendor_dir / "plotly.min.js")) + "\n  " +
                              script(read_asset(assets.static_dir / "plots.js")) + "\n  " +
                              script(read_asset(assets.report_dir / "report.js"));
  return fill(read_asset(assets.report_dir / "report.html"),
              {{"TITLE", escape_html(data.at("campaign").get<std::string>())},
               {"STYLE", style},
               {"DATA", embeddable_json(data)},
               {"SCRIPTS", scripts}});
}

}  // namespace fsidoe::web
