// SPDX-License-Identifier: Apache-2.0
#pragma once
// Renders a robot's figures with gnuplot in a child process, so the monitor's loop never waits
// for it: render() writes the fixed script (figure_script.hpp) into the robot's folder and starts
// `gnuplot -c figures.gp ARGS` there, unless the previous run is still going; finish() waits for
// the running one (at exit). render_script() does the same for another fixed script (Fig. 5,
// basin_figure.hpp). No shell is involved: the child is spawned with an argument vector.

#include <sys/types.h>

#include <string>
#include <vector>

#include "hk/monitor/figure_script.hpp"

namespace hk::monitor {

class FigureRenderer {
 public:
  explicit FigureRenderer(std::string log_prefix) : log_prefix_(std::move(log_prefix)) {}
  ~FigureRenderer() { finish(); }
  FigureRenderer(const FigureRenderer&) = delete;
  FigureRenderer& operator=(const FigureRenderer&) = delete;

  // Returns false when gnuplot is still busy with the previous figures (nothing started), or
  // cannot be started.
  bool render(const FigureInputs& in);
  // Writes `script` (fixed text of ours) as DIR/FILE and starts `gnuplot -c FILE ARGS...` in DIR,
  // its output in DIR/NAME.log for FILE NAME.gp; the same busy and failure rules as render().
  bool render_script(const std::string& dir, const std::string& file, const std::string& script,
                     const std::vector<std::string>& arguments);
  // Waits for a running gnuplot; false if it failed.
  bool finish();

 private:
  bool busy();
  void note(int status);

  std::string log_prefix_;
  std::string log_path_;
  pid_t child_ = 0;
  bool ok_ = true;
  bool warned_ = false;
};

}  // namespace hk::monitor
