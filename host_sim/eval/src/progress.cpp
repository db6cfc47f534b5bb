#include "eval/progress.hpp"

#include <cstdio>
#include <utility>

namespace mu::eval {

ProgressReporter::ProgressReporter(std::string tool, std::string label)
    : tool_(std::move(tool)), label_(std::move(label)), started_(Clock::now()), last_(started_) {}

void ProgressReporter::update(double fraction, const char* what) {
  const Clock::time_point now = Clock::now();
  if (now - started_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(500)) {
    return;
  }
  last_ = now;
  std::fprintf(stderr, "%s: %s: %s %3.0f %%\n", tool_.c_str(), label_.c_str(), what, 100.0 * fraction);
}

}  // namespace mu::eval
