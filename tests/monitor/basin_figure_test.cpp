// SPDX-License-Identifier: Apache-2.0
// Fig. 5 for a basin run (basin_figure.hpp): drawn from the records and the episodes, with or
// without episodes, and a fixed script that runs nothing it is handed.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "hk/monitor/basin_figure.hpp"
#include "hk/monitor/figure_renderer.hpp"

using namespace hk::monitor;

namespace {

// 200 s of records: det A falling over [60, 100) s and back after, and three sensor spectra
// (1 s hop, bins to 3 Hz) with a peak at 1 Hz during [60, 100).
std::string basin_run(const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream state(dir + "/state.csv");
  state << "step,seq,t,E,xi_norm,det_A\n";
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.1 * k;
    const double det = t >= 60 && t < 100 ? 0.5 * (100 - t) / 40 : 0.5;
    state << k << ',' << k << ',' << t << ",0,0," << det << '\n';
  }
  for (int c = 0; c < 3; ++c) {
    std::ofstream spectrum(dir + "/spectrogram_x" + std::to_string(c) + ".csv");
    spectrum << "t,f,power\n";
    for (int w = 10; w < 200; ++w) {
      for (int b = 0; b <= 30; ++b) {
        const bool peak = w >= 60 && w < 100 && b == 10;
        spectrum << w << ',' << 0.1 * b << ',' << (peak ? 100.0 : 0.01) << '\n';
      }
      spectrum << '\n';
    }
  }
  return dir;
}

}  // namespace

TEST_CASE("Fig5IsDrawnWithItsEpisodesMarked", "[monitor][figures]") {
  const std::string dir = basin_run("basin_figure_test");
  const std::string pwned = std::filesystem::absolute(dir + "/PWNED").string();
  for (std::size_t n : {std::size_t{0}, std::size_t{2}}) {
    std::vector<EpisodeSpan> episodes;
    if (n == 2) episodes = {{60, 100, 5, true}, {150, 170.5, 3, true}};
    write_episodes_csv(dir, episodes);
    std::ifstream csv(dir + "/episodes.csv");
    std::string header, first;
    std::getline(csv, header);
    CHECK(header == "# start_s,end_s,laps");
    if (n == 2) {
      std::getline(csv, first);
      CHECK(first == "60,100,5");
    }
    std::filesystem::remove(dir + "/fig5.png");
    std::filesystem::remove(dir + "/fig5.svg");
    FigureRenderer renderer("test");
    REQUIRE(renderer.render_script(
        dir, "fig5.gp", basin_figure_script(),
        basin_figure_arguments("r'\nsystem 'touch " + pwned + "'\n#", true, n)));
    CHECK(renderer.finish());
    CHECK(std::filesystem::file_size(dir + "/fig5.png") > 10000);
    CHECK(std::filesystem::exists(dir + "/fig5.svg"));
    CHECK(std::filesystem::exists(dir + "/fig5.log"));
    CHECK_FALSE(std::filesystem::exists(pwned));
  }
  CHECK(basin_figure_script().find("system") == std::string::npos);
  CHECK(basin_figure_script().find('@') == std::string::npos);  // no macros
  std::filesystem::remove_all(dir);
}
