#include "engine/results/csv.hpp"

namespace fsidoe::results {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

CsvError::CsvError(int line, int column, const std::string& problem)
    : std::runtime_error(std::to_string(line) + ":" + std::to_string(column) + ": " + problem),
      line_(line),
      column_(column) {}

namespace {

// Walks the text byte by byte, knowing the line and column of each.
class Reader {
 public:
  explicit Reader(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }

  bool done() const { return at_ >= text_.size(); }
  char peek() const { return text_[at_]; }
  char next_byte() const { return at_ + 1 < text_.size() ? text_[at_ + 1] : '\0'; }
  void advance() {
    if (text_[at_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++at_;
  }
  int line() const { return line_; }
  int column() const { return column_; }

  // At a CR: it must end a line (CRLF); both are taken.
  void line_break_from_cr() {
    if (next_byte() != '\n') throw CsvError(line_, column_, "a carriage return without its line feed");
    advance();
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
  int line_ = 1, column_ = 1;
};

// A quoted field, from its opening quote to just past its closing one.
std::string quoted_field(Reader& in) {
  const int line = in.line(), column = in.column();
  in.advance();
  std::string field;
  while (!in.done()) {
    if (in.peek() == '"') {
      if (in.next_byte() != '"') {
        in.advance();
        return field;
      }
      in.advance();  // a doubled quote: one quote of text
    }
    field += in.peek();
    in.advance();
  }
  throw CsvError(line, column, "a quoted field that is never closed (no closing '\"')");
}

}  // namespace

std::vector<CsvRecord> parse_csv(std::string_view text) {
  Reader in(text);
  std::vector<CsvRecord> records;
  while (!in.done()) {
    CsvRecord record{in.line(), {}};
    for (;;) {  // one field after another until the record's line break
      std::string field;
      if (!in.done() && in.peek() == '"') {
        field = quoted_field(in);
        if (!in.done() && in.peek() != ',' && in.peek() != '\r' && in.peek() != '\n')
          throw CsvError(in.line(), in.column(),
                         std::string("'") + in.peek() +
                             "' after the closing quote of a field (a quoted field "
                             "ends at its quote: a quote inside it is doubled)");
      } else {
        while (!in.done() && in.peek() != ',' && in.peek() != '\r' && in.peek() != '\n') {
          if (in.peek() == '"')
            throw CsvError(in.line(), in.column(),
                           "a quote inside an unquoted field (quote the whole field and double its quotes)");
          field += in.peek();
          in.advance();
        }
      }
      record.fields.push_back(std::move(field));
      if (in.done()) break;
      const char separator = in.peek();
      if (separator == '\r') in.line_break_from_cr();
      in.advance();
      if (separator != ',') break;
    }
    // An empty line is no record (a table's trailing blank line, a spacer).
    if (!(record.fields.size() == 1 && record.fields[0].empty())) records.push_back(std::move(record));
  }
  return records;
}

}  // namespace fsidoe::results
