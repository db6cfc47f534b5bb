// Replay throughput: the whole offline pipeline (log parsing, ReplayPort, Ecu with the estimator,
// output formatting) on a candump log held in memory, output discarded. Reports the real-time factor,
// seconds of log per second of wall time (issue 5 asks for at least 1000 on the 10-minute cruise).
//
//   mu_replay_benchmark [benchmark flags] LOG
//   cmake --build <dir> --target mu_replay_benchmark_cruise   (generates the cruise log with mu_sim)

#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "replay_session.hpp"

namespace {

// Counts what the replay writes and throws it away: the benchmark measures the ECU, not the disk.
class DiscardSink final : public mu::hal::ByteSink {
 public:
  bool write(const char* /*data*/, std::size_t length) override {
    bytes += length;
    return true;
  }
  std::size_t bytes = 0;
};

void replay_from_memory(benchmark::State& state, const std::string& log) {
  const mu::est::Calibration<float> calibration{};
  double log_seconds = 0.0;
  std::size_t output_bytes = 0;
  for (auto _ : state) {
    mu::hal::MemoryByteSource source(log.data(), log.size());
    DiscardSink sink;
    const mu::host::ReplaySummary summary =
        mu::host::replay_log(source, sink, nullptr, calibration, mu::hal::ReplayOptions{}, {});
    log_seconds = static_cast<double>(summary.end_us - summary.start_us) / 1.0e6;
    output_bytes = sink.bytes;
    benchmark::DoNotOptimize(summary.diagnostics.mu_peak);
  }
  state.counters["log_s"] = log_seconds;
  state.counters["output_bytes"] = static_cast<double>(output_bytes);
  // seconds of log per second of replay
  state.counters["real_time_factor"] =
      benchmark::Counter(log_seconds, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc != 2) {
    std::fprintf(stderr, "usage: mu_replay_benchmark [benchmark flags] LOG\n");
    return 2;
  }
  std::ifstream file(argv[1], std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  const std::string log = text.str();
  if (log.empty()) {
    std::fprintf(stderr, "mu_replay_benchmark: '%s' is empty or unreadable\n", argv[1]);
    return 1;
  }
  // The rate counter divides by CPU time: the replay is one thread, and on a shared machine its wall time
  // measures the other processes too. The table still shows both.
  benchmark::RegisterBenchmark("replay_from_memory", replay_from_memory, log)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(3.0);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
