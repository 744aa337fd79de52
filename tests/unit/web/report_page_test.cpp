// `fsidoe report`'s page (web/report/report_page): the user's strings cannot break out of where they are
// put, the scripts are the very files base64-encoded, and a missing part is named.
#include "web/report/report_page.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace fsidoe;
using nlohmann::json;

namespace {

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base64_decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = bits << 6 | static_cast<unsigned>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xFF);
    }
  }
  return out;
}

// The payloads of the page's data: scripts, in order.
std::vector<std::string> scripts(const std::string& page) {
  const std::string open = R"(<script src="data:text/javascript;base64,)";
  std::vector<std::string> out;
  for (auto at = page.find(open); at != std::string::npos; at = page.find(open, at + 1)) {
    const auto start = at + open.size();
    out.push_back(base64_decode(page.substr(start, page.find('"', start) - start)));
  }
  return out;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const json kData = {{"campaign", "<b>&\"x'</title>"},
                    {"spec", {{"note", "</script><!--<script>alert(1)</script>"}, {"at", "@DATA@ @TITLE@"}}}};

}  // namespace

TEST(ReportPage, TheUsersStringsStayWhereTheyArePut) {
  const auto page = web::render_report(kData);
  // The title, HTML-escaped, in <title> and <h1>.
  EXPECT_EQ(count(page, "fsidoe report: &lt;b&gt;&amp;&quot;x&#39;&lt;/title&gt;"), 2u);
  // The data, every '<' escaped: the only "</script>"s end the page's own four script elements.
  EXPECT_EQ(count(page, "</script>"), 4u);
  EXPECT_EQ(count(page, "<!--<script>"), 0u);
  const std::string open = R"(<script type="application/json" id="report-data">)";
  const auto start = page.find(open) + open.size();
  EXPECT_EQ(json::parse(page.substr(start, page.find("</script>", start) - start)), kData);
  // Markers inside the data are not filled in again.
  EXPECT_EQ(count(page, "@DATA@ @TITLE@"), 1u);
}

TEST(ReportPage, ItsScriptsArePlotlyAndTheDashboardsPlotsAndTheReportsInThisOrder) {
  const auto assets = web::installed_assets();
  EXPECT_EQ(scripts(web::render_report(kData, assets)),
            (std::vector<std::string>{read(assets.vendor_dir / "plotly.min.js"),
                                      read(assets.static_dir / "plots.js"),
                                      read(assets.report_dir / "report.js")}));
}

TEST(ReportPage, AMissingPartIsNamed) {
  auto assets = web::installed_assets();
  assets.vendor_dir = "/nonexistent/plotly";
  try {
    web::render_report(kData, assets);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot read /nonexistent/plotly/plotly.min.js, a part of the report's page");
  }
}
