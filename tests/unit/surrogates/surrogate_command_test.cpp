// Drives `fsidoe surrogate fit` through CLI11 with argv, as the fsidoe main does.
#include "engine/cli/surrogate_command.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "surrogates/ensemble.hpp"
#include "tests/unit/surrogates/test_data.hpp"

namespace fs = fsidoe::surrogates;
namespace ft = fsidoe::surrogates::testing;

namespace {

struct Result {
  int code = 0;
  std::string out, err;
};

// Runs the command line as fsidoe's main does: parse, and app.exit() for the exit code.
Result run(std::vector<std::string> args) {
  CLI::App app("fsidoe");
  app.require_subcommand(1);
  fsidoe::cli::add_surrogate_command(app);
  args.insert(args.begin(), "fsidoe");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  Result r;
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    r.code = app.exit(e, out, err);
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

class SurrogateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fsidoe_surrogate_command_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
    // 12 points: a in [1, 100] (fitted in log10), b in [0, 1], y smooth in (log10 a, b).
    U_ = ft::maximin_design(12, 2, 201);
    y_ = ft::smooth_values(U_);
    std::ofstream data(path("data.csv"));
    data << "a,b,label,y\n";
    for (Eigen::Index i = 0; i < U_.rows(); ++i)
      data << std::setprecision(17) << std::pow(10.0, 2.0 * U_(i, 0)) << "," << U_(i, 1) << ",p" << i << ","
           << y_[i] << "\n";
    std::ofstream points(path("points.csv"));
    points << "b,a\n0.5,10\n0.25,3\n0.9,80\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }

  std::filesystem::path dir_;
  Eigen::MatrixXd U_;
  Eigen::VectorXd y_;
};

}  // namespace

TEST_F(SurrogateCommand, JsonMatchesTheLibraryFit) {
  const Result r = run({"surrogate", "fit", path("data.csv"), "--inputs", "a,b", "--output", "y", "--log",
                        "a", "--predict", path("points.csv"), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);

  // The same fit through the library, in the scaled space (log10 a, b); 17 digits read back exactly.
  Eigen::MatrixXd X(12, 2);
  for (Eigen::Index i = 0; i < 12; ++i)
    X(i, 0) = std::log10(std::pow(10.0, 2.0 * U_(i, 0)));  // as written, read
  X.col(1) = U_.col(1);
  Eigen::MatrixXd P(3, 2);
  P << 1.0, 0.5, std::log10(3.0), 0.25, std::log10(80.0), 0.9;
  const fs::Ensemble e = fs::Ensemble::fit(X, y_, fs::UnitBox::bounding(X));
  const fs::EnsemblePrediction p = e.predict(P);

  ASSERT_EQ(j.at("members").size(), 8u);
  double sum = 0.0;
  for (std::size_t i = 0; i < 8; ++i) {
    const nlohmann::json& m = j.at("members")[i];
    EXPECT_EQ(m.at("name"), e.member(i).name());
    EXPECT_NEAR(m.at("press").get<double>(), e.press()[static_cast<Eigen::Index>(i)], 1e-12);
    sum += m.at("weight").get<double>();
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(j.at("ensemble_press").get<double>(), *e.ensemble_press(), 1e-12);
  ASSERT_EQ(j.at("predictions").size(), 3u);
  for (Eigen::Index r = 0; r < 3; ++r) {
    const nlohmann::json& q = j.at("predictions")[static_cast<std::size_t>(r)];
    EXPECT_NEAR(q.at("mean").get<double>(), p.mean[r], 1e-9 * (1 + std::abs(p.mean[r])));
    EXPECT_NEAR(q.at("uncertainty").get<double>(), p.uncertainty[r], 1e-9);
    EXPECT_NEAR(q.at("members").at("KRG").get<double>(), p.members(r, 1), 1e-9 * (1 + std::abs(p.mean[r])));
    EXPECT_EQ(q.at("members").size(), 8u);
  }
}

TEST_F(SurrogateCommand, TextTableAndMemberSelection) {
  const Result r = run({"surrogate", "fit", path("data.csv"), "--inputs", "a,b", "--output", "y", "--members",
                        "PRS, KRG ,SVR5", "--best", "1", "--predict", path("points.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("fitted 3 members"), std::string::npos) << r.out;
  for (const char* name : {"PRS", "KRG", "SVR5", "ensemble RMS PRESS*", "predictions for", "uncertainty"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
  EXPECT_EQ(r.out.find("SVR1"), std::string::npos);
  // Best 1: exactly one weight of 1.
  EXPECT_NE(r.out.find("1.0000"), std::string::npos) << r.out;

  const Result j = run({"surrogate", "fit", path("data.csv"), "--inputs", "a,b", "--output", "y", "--members",
                        "PRS,KRG", "--best", "1", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const nlohmann::json out = nlohmann::json::parse(j.out);
  EXPECT_EQ(out.at("members")[0].at("weight").get<double>() + out.at("members")[1].at("weight").get<double>(),
            1.0);
  EXPECT_TRUE(out.at("predictions").empty());
}

// RFC 4180 as spreadsheets and `fsidoe export` write it: quoted fields with commas, doubled quotes and line
// breaks in them, quoted numbers, CRLF line ends, a byte order mark: the same fit as the plain table.
TEST_F(SurrogateCommand, ReadsQuotedFieldsEmbeddedCommasDoubledQuotesAndCrlf) {
  std::ostringstream table;
  table << "\xEF\xBB\xBF\"a\",b,\"label, with \"\"quotes\"\"\",y\r\n";
  for (Eigen::Index i = 0; i < U_.rows(); ++i)
    table << std::setprecision(17) << std::pow(10.0, 2.0 * U_(i, 0)) << ",\"" << U_(i, 1) << "\",\"p" << i
          << ", \"\"run\"\"\r\nline two\"," << y_[i] << "\r\n";
  write("quoted.csv", table.str());
  const std::vector<std::string> fit = {"--inputs", "a,b",       "--output",         "y",     "--log",
                                        "a",        "--predict", path("points.csv"), "--json"};
  std::vector<std::string> plain = {"surrogate", "fit", path("data.csv")},
                           quoted = {"surrogate", "fit", path("quoted.csv")};
  plain.insert(plain.end(), fit.begin(), fit.end());
  quoted.insert(quoted.end(), fit.begin(), fit.end());
  const Result from_plain = run(plain), from_quoted = run(quoted);
  ASSERT_EQ(from_quoted.code, 0) << from_quoted.err;
  ASSERT_EQ(from_plain.code, 0) << from_plain.err;
  EXPECT_EQ(from_quoted.out, from_plain.out);
  // A quoted column name is matched without its quotes, and with its comma.
  write("named.csv", "\"St, the Strouhal number\",y\n0.1,1\n0.2,2\n0.3,2.5\n0.4,2.7\n");
  const Result named =
      run({"surrogate", "fit", path("named.csv"), "--inputs", "x", "--output", "y", "--members", "PRS"});
  EXPECT_EQ(named.err,
            "error: " + path("named.csv") + ": no column \"x\" (columns: St, the Strouhal number, y)\n");
}

TEST_F(SurrogateCommand, ErrorsNameFileLineAndColumnAndExitWith2) {
  write("bad_number.csv", "a,b,y\n1,2,3\n2,x7,4\n");
  write("quote_inside.csv", "a,b,y\n1,2,3\n2,4\"x\",5\n");
  write("after_quote.csv", "a,b,y\n1,\"2\"x,3\n");
  write("unclosed.csv", "a,b,y\r\n1,2,3\r\n2,\"4,5\r\n6,7,8\r\n");
  write("lone_cr.csv", "a,b,y\r1,2,3\n");
  write("bad_fields.csv", "a,b,y\n1,2,3\n2,4\n");
  write("negative.csv", "a,b,y\n1,2,3\n-2,4,5\n");
  write("constant.csv", "a,b,y\n1,2,3\n2,2,4\n3,2,5\n");
  write("empty.csv", "");
  write("header_only.csv", "a,b,y\n");
  const std::string data = path("data.csv");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{path("missing.csv"), "--inputs", "a,b", "--output", "y"}, "cannot open " + path("missing.csv")},
      {{data, "--inputs", "a,c", "--output", "y"}, data + ": no column \"c\" (columns: a, b, label, y)"},
      {{path("bad_number.csv"), "--inputs", "a,b", "--output", "y"},
       path("bad_number.csv") + ":3: column \"b\": \"x7\" is not a number"},
      {{path("bad_fields.csv"), "--inputs", "a,b", "--output", "y"},
       path("bad_fields.csv") + ":3: 2 fields, the header has 3"},
      {{path("quote_inside.csv"), "--inputs", "a,b", "--output", "y"},
       path("quote_inside.csv") +
           ":3:4: a quote inside an unquoted field (quote the whole field and double its quotes)"},
      {{path("after_quote.csv"), "--inputs", "a,b", "--output", "y"},
       path("after_quote.csv") + ":2:6: 'x' after the closing quote of a field (a quoted field ends at its "
                                 "quote: a quote inside it is "
                                 "doubled)"},
      {{path("unclosed.csv"), "--inputs", "a,b", "--output", "y"},
       path("unclosed.csv") + ":3:3: a quoted field that is never closed (no closing '\"')"},
      {{path("lone_cr.csv"), "--inputs", "a,b", "--output", "y"},
       path("lone_cr.csv") + ":1:6: a carriage return without its line feed"},
      {{path("negative.csv"), "--inputs", "a,b", "--output", "y", "--log", "a"},
       path("negative.csv") + ":3: column \"a\": --log needs positive values, got -2"},
      {{data, "--inputs", "a,b", "--output", "y", "--log", "y"}, "--log y: not one of the --inputs (a, b)"},
      {{path("constant.csv"), "--inputs", "a,b", "--output", "y"},
       path("constant.csv") + ": column \"b\" is constant; drop it from --inputs"},
      {{path("empty.csv"), "--inputs", "a,b", "--output", "y"},
       path("empty.csv") + ": empty file (expected a header line)"},
      {{path("header_only.csv"), "--inputs", "a,b", "--output", "y"},
       path("header_only.csv") + ": no data rows"},
      {{data, "--inputs", "a,b", "--output", "y", "--members", "PRS,RBF"},
       data + ": ensemble: unknown member \"RBF\" (members: PRS, KRG, SVR1, SVR2, SVR3, SVR4, SVR5, SVR6)"},
      {{data, "--inputs", "a,b", "--output", "y", "--best", "9"},
       data + ": ensemble: best 9 exceeds the 8 members"},
      {{data, "--inputs", "a,b", "--output", "label"}, data + ":2: column \"label\": \"p0\" is not a number"},
      {{data, "--inputs", "a,b", "--output", "y", "--predict", path("bad_fields.csv"), "--members", "PRS"},
       path("bad_fields.csv") + ":3: 2 fields, the header has 3"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> argv = {"surrogate", "fit"};
    argv.insert(argv.end(), args.begin(), args.end());
    const Result r = run(argv);
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_EQ(r.err, "error: " + message + "\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_F(SurrogateCommand, MissingRequiredOptionIsAParseError) {
  const Result r = run({"surrogate", "fit", path("data.csv"), "--inputs", "a,b"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--output is required"), std::string::npos) << r.err;
}
