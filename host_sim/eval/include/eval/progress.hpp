#pragma once
// Progress lines on stderr for long evaluations: at most two per second of wall time, and none for steps
// that finish within a second, so short runs stay quiet.

#include <chrono>
#include <string>

namespace mu::eval {

class ProgressReporter {
 public:
  ProgressReporter(std::string tool, std::string label);

  // `fraction` of the work done, 0..1; `what` says what is being done ("reading the log").
  void update(double fraction, const char* what);

 private:
  using Clock = std::chrono::steady_clock;
  std::string tool_;
  std::string label_;
  Clock::time_point started_;
  Clock::time_point last_;
};

}  // namespace mu::eval
