# rcap statistics: Fisher's exact test, binomial intervals, binned success curves, reports.
add_library(rcap_stats
  binning.cc
  bootstrap.cc
  fisher.cc
  gate.cc
  report.cc
  condition_table.cc
)
add_library(rcap::stats ALIAS rcap_stats)
target_include_directories(rcap_stats PUBLIC ${PROJECT_SOURCE_DIR})
# Base only (random streams, CSV), OpenMP for the bootstrap; Boost.Math is header-only. No MuJoCo,
# no HDF5.
target_link_libraries(rcap_stats PUBLIC rcap_base PRIVATE OpenMP::OpenMP_CXX Boost::headers)

add_executable(rcap-stats apps/rcap_stats.cc)
# The command reads outcomes files (formats); it needs neither MuJoCo nor the planner.
target_link_libraries(rcap-stats PRIVATE rcap_stats rcap_formats rcap_version Boost::program_options)
