#pragma once
// Plots of one run through gnuplot: the data files and the script are written by mu_eval, then gnuplot
// draws one PNG (pngcairo when the installed gnuplot has it, else the libgd png terminal) with five
// panels: estimate with its 5/95 % bounds against the truth, MUE_Status (with the injected faults), slip
// ratio per wheel, slip angle per wheel, and excitation (MUE_Excitation against the truth's utilisation).
// The script can be re-run by hand: `cd <dir> && gnuplot <stem>.gp`.

#include <string>
#include <vector>

#include "eval/fault_list.hpp"
#include "eval/output_log.hpp"
#include "eval/truth_series.hpp"

namespace mu::eval {

struct PlotInput {
  std::string
      stem;  // file names: <stem>.gp, <stem>_estimate.dat, <stem>_truth.dat, <stem>_faults.dat, <stem>.png
  std::string title;  // shown above the panels
  std::string reference_name;
  const TruthSeries* truth = nullptr;
  const std::vector<double>* reference = nullptr;    // scalar truth at the truth rows
  const std::vector<double>* utilisation = nullptr;  // largest wheel utilisation at the truth rows
  const std::vector<RoadFrictionSample>* estimate = nullptr;
  const std::vector<InjectedFault>* faults = nullptr;
};

struct PlotFiles {
  std::string script;
  std::string image;
};

// Writes the data files and the script into `directory` (created if needed). Throws EvalError when a file
// cannot be written.
PlotFiles write_plot_files(const std::string& directory, const PlotInput& input);

enum class GnuplotOutcome { kDrawn, kNotInstalled, kFailed };

// Runs `gnuplot <script>` in the script's directory and waits for it; gnuplot's messages go to
// <script>.log.
GnuplotOutcome run_gnuplot(const std::string& script);

}  // namespace mu::eval
