#include "eval/csv_table.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace mu::eval {

namespace {

std::string_view trim(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) {
    return {};
  }
  const std::size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

}  // namespace

std::string column_name(std::string_view header_field) {
  std::string_view name = trim(header_field);
  const std::size_t bracket = name.find('[');
  if (bracket != std::string_view::npos) {
    name = trim(name.substr(0, bracket));
  }
  return std::string(name);
}

std::optional<double> parse_number(std::string_view text) {
  const std::string copy(trim(text));
  if (copy.empty()) {
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || errno == ERANGE) {
    return std::nullopt;
  }
  return value;
}

CsvTable CsvTable::read_file(const std::string& path, const WarningSink& warn) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw EvalError(path + ": cannot be opened");
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) {
    throw EvalError(path + ": read error");
  }
  return parse(text.str(), path, warn);
}

CsvTable CsvTable::parse(std::string_view text, const std::string& source, const WarningSink& warn) {
  CsvTable table;
  table.source_ = source;
  std::size_t line_number = 0;
  std::size_t start = 0;
  bool have_header = false;
  while (start < text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::size_t end = newline == std::string_view::npos ? text.size() : newline;
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (is_blank(line)) {
      continue;
    }
    std::vector<std::string> fields = split_fields(line);
    if (!have_header) {
      for (const std::string& field : fields) {
        table.names_.push_back(column_name(field));
      }
      have_header = true;
      continue;
    }
    if (fields.size() != table.names_.size()) {
      if (warn) {
        warn(source + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
             " fields where the header has " + std::to_string(table.names_.size()) + " (line skipped)");
      }
      continue;
    }
    table.rows_.push_back({line_number, std::move(fields)});
  }
  if (!have_header) {
    throw EvalError(source + ": empty file (no header row)");
  }
  return table;
}

std::optional<std::size_t> CsvTable::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) {
      return i;
    }
  }
  return std::nullopt;
}

std::size_t CsvTable::column(std::string_view name) const {
  const std::optional<std::size_t> index = find_column(name);
  if (!index) {
    throw EvalError(source_ + ": missing column '" + std::string(name) + "'");
  }
  return *index;
}

std::optional<double> CsvTable::number(std::size_t row, std::size_t column) const {
  return parse_number(cell(row, column));
}

}  // namespace mu::eval
