#include "eval/plot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "eval/csv_table.hpp"

namespace mu::eval {

namespace {

constexpr double kRadToDeg = 57.29577951308232;
// exit status of a child whose exec failed: the shell's "command not found"
constexpr int kExecFailed = 127;

void write_number(std::ofstream& out, double value) {
  if (std::isfinite(value)) {
    out << ' ' << value;
  } else {
    out << " NaN";
  }
}

std::ofstream open_for_writing(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    throw EvalError(path.string() + ": cannot be written");
  }
  out.precision(6);
  return out;
}

void close_checked(std::ofstream& out, const std::filesystem::path& path) {
  out.close();
  if (!out) {
    throw EvalError(path.string() + ": write error");
  }
}

// Columns: 1 time, 2 status (NaN = SNA or out of range), 3 MuPeak, 4 MuLower, 5 MuUpper, 6 excitation [%].
void write_estimate(const std::filesystem::path& path, const std::vector<RoadFrictionSample>& estimate) {
  std::ofstream out = open_for_writing(path);
  out << "# time status mu lower upper excitation_percent\n";
  for (const RoadFrictionSample& s : estimate) {
    out << s.time;
    const bool known_status = s.status <= static_cast<std::uint8_t>(OutputStatus::kFault);
    write_number(out,
                 known_status ? static_cast<double>(s.status) : std::numeric_limits<double>::quiet_NaN());
    write_number(out, s.mu);
    write_number(out, s.lower);
    write_number(out, s.upper);
    write_number(out, s.excitation);
    out << '\n';
  }
  close_checked(out, path);
}

// Columns: 1 time, 2 scalar truth, 3-6 mu, 7-10 kappa, 11-14 alpha [deg] (FL FR RL RR), 15 utilisation.
void write_truth(const std::filesystem::path& path, const PlotInput& input) {
  const TruthSeries& truth = *input.truth;
  std::ofstream out = open_for_writing(path);
  out << "# time reference mu_FL..RR kappa_FL..RR alpha_deg_FL..RR max_utilisation\n";
  for (std::size_t i = 0; i < truth.size(); ++i) {
    out << truth.time[i];
    write_number(out, (*input.reference)[i]);
    for (const WheelSeries* series : {&truth.mu, &truth.kappa}) {
      for (const std::vector<double>& wheel : *series) {
        write_number(out, wheel[i]);
      }
    }
    for (const std::vector<double>& wheel : truth.alpha) {
      write_number(out, wheel[i] * kRadToDeg);
    }
    write_number(out, (*input.utilisation)[i]);
    out << '\n';
  }
  close_checked(out, path);
}

void write_faults(const std::filesystem::path& path, const std::vector<InjectedFault>& faults) {
  std::ofstream out = open_for_writing(path);
  out << "# time\n";
  for (const InjectedFault& fault : faults) {
    out << fault.time << '\n';
  }
  close_checked(out, path);
}

bool wheels_differ(const TruthSeries& truth) {
  for (std::size_t i = 0; i < truth.size(); ++i) {
    for (std::size_t wheel = 1; wheel < kWheels; ++wheel) {
      if (truth.mu[wheel][i] != truth.mu[0][i]) {
        return true;
      }
    }
  }
  return false;
}

// gnuplot single-quoted strings end at the next quote; titles come from file names.
std::string quoted(std::string text) {
  for (char& c : text) {
    if (c == '\'') {
      c = '"';
    }
  }
  return "'" + text + "'";
}

void write_script(const std::filesystem::path& path, const PlotInput& input, bool per_wheel_truth,
                  bool have_faults) {
  const std::string estimate = quoted(input.stem + "_estimate.dat");
  const std::string truth = quoted(input.stem + "_truth.dat");
  const std::string faults = quoted(input.stem + "_faults.dat");
  const TruthSeries& series = *input.truth;
  std::ofstream out = open_for_writing(path);
  out << "# Written by mu_eval; run as: gnuplot " << path.filename().string() << "\n"
      << "if (strstrt(GPVAL_TERMINALS, ' pngcairo') > 0) {\n"
      << "  set terminal pngcairo size 1400,1700 font ',10' noenhanced\n"
      << "} else {\n"
      << "  set terminal png size 1400,1700 noenhanced\n"
      << "}\n"
      << "set output " << quoted(input.stem + ".png") << "\n"
      << "set multiplot layout 5,1 title " << quoted(input.title) << "\n"
      << "set grid\nset lmargin 12\nset rmargin 4\nset key outside right top vertical\n"
      << "set xrange [" << series.time.front() << ":" << series.time.back() << "]\n"
      << "set xlabel 'time [s]'\n";
  out << "set ylabel 'mu_peak [-]'\nset yrange [0:*]\nset offsets 0, 0, graph 0.08, 0\n"
      << "plot " << estimate << " using 1:4:5 with filledcurves lc rgb '#bcd4f5' title '5..95 % bounds', \\\n"
      << "     " << estimate << " using 1:3 with lines lw 1.5 lc rgb '#1f5fbf' title 'MuPeak', \\\n";
  if (per_wheel_truth) {
    out << "     for [w=0:3] " << truth
        << " using 1:(column(3+w)) with lines dt 2 lw 1 title 'truth '.word('FL FR RL RR', w+1), \\\n";
  }
  out << "     " << truth << " using 1:2 with lines lw 2 lc rgb 'black' title "
      << quoted("truth (" + input.reference_name + ")") << "\n";
  out << "unset offsets\nset ylabel 'MUE_Status'\nset yrange [-0.5:5.5]\n"
      << "set ytics ('Init' 0, 'NotExcited' 1, 'Converging' 2, 'Valid' 3, 'Degraded' 4, 'Fault' 5)\n"
      << "plot " << estimate << " using 1:2 with steps lw 2 lc rgb '#1f5fbf' title 'status'";
  if (have_faults) {
    out << ", \\\n     " << faults
        << " using 1:(-0.25) with points pt 7 ps 0.6 lc rgb '#d62728' title 'injected faults'";
  }
  out << "\nset ytics autofreq\nset yrange [*:*]\n";
  out << "set ylabel 'slip ratio kappa [-]'\n"
      << "plot for [w=0:3] " << truth << " using 1:(column(7+w)) with lines title word('FL FR RL RR', w+1)\n";
  out << "set ylabel 'slip angle alpha [deg]'\n"
      << "plot for [w=0:3] " << truth
      << " using 1:(column(11+w)) with lines title word('FL FR RL RR', w+1)\n";
  out << "set ylabel 'excitation [%]'\nset yrange [0:*]\n"
      << "plot " << estimate << " using 1:6 with lines lw 1.5 title 'MUE_Excitation', \\\n"
      << "     " << truth << " using 1:(100*$15) with lines lc rgb 'black' title 'truth: max |F|/(mu Fz)'\n"
      << "unset multiplot\n";
  close_checked(out, path);
}

}  // namespace

PlotFiles write_plot_files(const std::string& directory, const PlotInput& input) {
  const std::filesystem::path dir(directory);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw EvalError(directory + ": cannot be created: " + error.message());
  }
  write_estimate(dir / (input.stem + "_estimate.dat"), *input.estimate);
  write_truth(dir / (input.stem + "_truth.dat"), input);
  const bool have_faults = input.faults != nullptr && !input.faults->empty();
  if (have_faults) {
    write_faults(dir / (input.stem + "_faults.dat"), *input.faults);
  }
  const std::filesystem::path script = dir / (input.stem + ".gp");
  write_script(script, input, wheels_differ(*input.truth), have_faults);
  return {script.string(), (dir / (input.stem + ".png")).string()};
}

GnuplotOutcome run_gnuplot(const std::string& script) {
  const std::filesystem::path path(script);
  const std::string directory = path.has_parent_path() ? path.parent_path().string() : ".";
  const std::string file = path.filename().string();
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    return GnuplotOutcome::kFailed;
  }
  if (child == 0) {
    // gnuplot's own remarks (an empty autoscaled range, say) go to a log beside the script, not the console.
    const int log = open((path.string() + ".log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      dup2(log, STDERR_FILENO);
      close(log);
    }
    if (chdir(directory.c_str()) == 0) {
      execlp("gnuplot", "gnuplot", file.c_str(), static_cast<char*>(nullptr));
    }
    _exit(kExecFailed);
  }
  int status = 0;
  if (waitpid(child, &status, 0) != child || !WIFEXITED(status)) {
    return GnuplotOutcome::kFailed;
  }
  if (WEXITSTATUS(status) == kExecFailed) {
    return GnuplotOutcome::kNotInstalled;
  }
  return WEXITSTATUS(status) == 0 ? GnuplotOutcome::kDrawn : GnuplotOutcome::kFailed;
}

}  // namespace mu::eval
