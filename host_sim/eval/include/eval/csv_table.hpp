#pragma once
// Comma-separated tables as the simulator and the evaluator write them: one header row of column names,
// each optionally followed by " [unit]", then rows of plain fields (no quoting: none of these files needs
// it). Columns are looked up by name, never by position, so a writer may add or reorder columns.

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mu::eval {

// An input the evaluation cannot use; the message names the file (and line or column where known).
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Receives one human-readable warning (a skipped line, a suspicious value); the caller decides where it goes.
using WarningSink = std::function<void(const std::string&)>;

class CsvTable {
 public:
  // Throws EvalError when the file cannot be read or has no header. Rows whose field count differs from
  // the header's are reported to `warn` with their line number and skipped.
  static CsvTable read_file(const std::string& path, const WarningSink& warn);
  static CsvTable parse(std::string_view text, const std::string& source, const WarningSink& warn);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return rows_.size(); }

  std::optional<std::size_t> find_column(std::string_view name) const;
  // Throws EvalError "<source>: missing column '<name>'".
  std::size_t column(std::string_view name) const;

  const std::string& cell(std::size_t row, std::size_t column) const { return rows_[row].fields[column]; }
  std::size_t line_of(std::size_t row) const { return rows_[row].line; }

  // The cell as a number, or nothing when it is not one (empty, text, trailing characters). "nan" and
  // "inf" are numbers here: the evaluator writes them for undefined metrics.
  std::optional<double> number(std::size_t row, std::size_t column) const;

 private:
  struct Row {
    std::size_t line;  // 1-based line in the source
    std::vector<std::string> fields;
  };

  std::string source_;
  std::vector<std::string> names_;
  std::vector<Row> rows_;
};

// "mu_peak_FL [-]" -> "mu_peak_FL"; surrounding blanks are dropped.
std::string column_name(std::string_view header_field);

std::optional<double> parse_number(std::string_view text);

}  // namespace mu::eval
