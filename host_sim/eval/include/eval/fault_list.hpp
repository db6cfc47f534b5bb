#pragma once
// The simulator's fault CSV (host_sim/sensors bus_log.hpp: time_s, frame_id, kind, detail), for the
// fault count in the table and the fault marks in the plots.

#include <string>
#include <vector>

#include "eval/csv_table.hpp"

namespace mu::eval {

struct InjectedFault {
  double time = 0.0;  // [s]
  std::string frame_id;
  std::string kind;
};

// Columns by name; a row with an unreadable time is reported to `warn` and skipped.
std::vector<InjectedFault> read_faults(const CsvTable& table, const WarningSink& warn);
std::vector<InjectedFault> read_faults_file(const std::string& path, const WarningSink& warn);

}  // namespace mu::eval
