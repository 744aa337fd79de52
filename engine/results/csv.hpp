// RFC 4180 tables: what `fsidoe export --format csv` and `fsidoe design --format csv` write, and what
// `fsidoe surrogate fit` reads (docs/architecture.md, "CSV").
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fsidoe::results {

// A field as RFC 4180 writes it: in double quotes, its own quotes doubled, when it holds a comma, a quote,
// a CR or an LF; as it is otherwise.
std::string csv_field(const std::string& text);

// A record and the line it begins on (1-based; a quoted field may span lines).
struct CsvRecord {
  int line = 0;
  std::vector<std::string> fields;
};

// A malformed field: "LINE:COLUMN: problem", 1-based, the column counted in bytes.
class CsvError : public std::runtime_error {
 public:
  CsvError(int line, int column, const std::string& problem);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_, column_;
};

// The records of `text`: separated by CRLF or LF (the last may lack one), fields by commas; a field in
// double quotes holds commas, line breaks and quotes (doubled) as text. A UTF-8 byte order mark before the
// first record is skipped, and so are empty lines. Throws CsvError at a quote inside an unquoted field,
// text after a closing quote, a quoted field that never closes, or a CR without its LF.
std::vector<CsvRecord> parse_csv(std::string_view text);

}  // namespace fsidoe::results
