#include "hk/monitor/figure_script.hpp"

#include <algorithm>
#include <sstream>

namespace hk::monitor {
namespace {

void spectrogram(std::ostringstream& s, const FigureInputs& in, char kind, int channels,
                 const std::string& what) {
  const int height = std::max(300, 220 * channels);
  s << "set terminal pngcairo size 1200," << height << " noenhanced\n"
    << "set output '" << in.dir << "/spectrogram_" << what << ".png'\n"
    << "set multiplot layout " << channels << ",1 title '" << in.robot << ": STFT of the " << what
    << " (log10 power)'\n"
    << "set view map\nunset key\nset ylabel 'Hz'\nset palette rgb 33,13,10\n";
  for (int c = 0; c < channels; ++c) {
    s << "set title '" << kind << c << "'\n"
      << (c + 1 == channels ? "set xlabel 'time (s)'\n" : "unset xlabel\n") << "splot '" << in.dir
      << "/spectrogram_" << kind << c << ".csv' using 1:2:(log10($3 + 1e-12)) with pm3d\n";
  }
  s << "unset multiplot\nunset view\nset view 60,30\nunset xlabel\nunset ylabel\n";
}

}  // namespace

std::string figure_script(const FigureInputs& in) {
  std::ostringstream s;
  s << "set datafile separator ','\nset key outside right\n";
  if (in.motor_spectra) spectrogram(s, in, 'y', in.motors, "motors");
  if (in.sensor_spectra) spectrogram(s, in, 'x', in.sensors, "sensors");
  const int k = std::min(in.sensors, in.motors);
  const int a_first = 8 + k;  // state.csv column of A_0_0
  const int c_first = a_first + in.sensors * in.motors;
  const int entries = std::min(in.max_entries, in.sensors * in.motors);
  if (in.state) {
    s << "set terminal pngcairo size 1200,500 noenhanced\n"
      << "set output '" << in.dir << "/det_A.png'\n"
      << "set title '" << in.robot << ": det A and the singular-value ratio of A'\n"
      << "set xlabel 'time (s)'\nset key top right inside\n"
      << "plot '" << in.dir << "/state.csv' using 3:6 with lines title 'det A', '' using 3:7 "
      << "with lines title 'smallest / largest singular value'\n";
  }
  if (in.state || in.motor_values) {
    const int panels = (in.state ? 2 : 0) + (in.motor_values ? 1 : 0);
    s << "set terminal pngcairo size 1200," << 300 * panels << " noenhanced\n"
      << "set output '" << in.dir << "/model_controller.png'\n"
      << "set multiplot layout " << panels << ",1 title '" << in.robot
      << ": model A, controller C and motor values'\nset key outside right\nunset xlabel\n";
    if (in.state) {
      s << "set title 'entries of A'\nplot for [i=" << a_first << ":" << a_first + entries - 1
        << "] '" << in.dir << "/state.csv' using 3:i with lines title columnheader(i)\n"
        << "set title 'entries of C'\nplot for [i=" << c_first << ":" << c_first + entries - 1
        << "] '" << in.dir << "/state.csv' using 3:i with lines title columnheader(i)\n";
    }
    if (in.motor_values) {
      s << "set title 'motor values y'\nset xlabel 'time (s)'\nplot for [i=3:" << 2 + in.motors
        << "] '" << in.dir << "/motors.csv' using 2:i with lines title columnheader(i)\n";
    }
    s << "unset multiplot\n";
  }
  if (in.pose) {
    s << "set terminal pngcairo size 800,800 noenhanced\n"
      << "set output '" << in.dir << "/trajectory.png'\n"
      << "set title '" << in.robot << ": path in the ground plane'\nset size ratio -1\n"
      << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nunset key\n"
      << "plot '" << in.dir << "/pose.csv' using 3:4 with lines\nset size noratio\n";
  }
  s << "unset output\n";
  return s.str();
}

}  // namespace hk::monitor
