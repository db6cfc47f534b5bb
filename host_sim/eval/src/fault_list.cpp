#include "eval/fault_list.hpp"

#include <cmath>

namespace mu::eval {

std::vector<InjectedFault> read_faults(const CsvTable& table, const WarningSink& warn) {
  const std::size_t time = table.column("time_s");
  const std::size_t frame = table.column("frame_id");
  const std::size_t kind = table.column("kind");
  std::vector<InjectedFault> faults;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const std::optional<double> at = table.number(row, time);
    if (!at || !std::isfinite(*at)) {
      if (warn) {
        warn(table.source() + ":" + std::to_string(table.line_of(row)) + ": column 'time_s': '" +
             table.cell(row, time) + "' is not a number (row skipped)");
      }
      continue;
    }
    faults.push_back({*at, table.cell(row, frame), table.cell(row, kind)});
  }
  return faults;
}

std::vector<InjectedFault> read_faults_file(const std::string& path, const WarningSink& warn) {
  return read_faults(CsvTable::read_file(path, warn), warn);
}

}  // namespace mu::eval
