# hk_monitor: the monitor's analysis (det A and singular values, short-time Fourier transforms),
# plain C++ on Eigen and FFTW. The hk-monitor daemon arrives with the rest of issue 5.
add_library(hk_monitor STATIC
  src/model_matrix_analysis.cpp
  src/short_time_fourier.cpp)
target_include_directories(hk_monitor PUBLIC include)
target_link_libraries(hk_monitor PUBLIC Eigen3::Eigen PkgConfig::FFTW3)
