# rcap statistics: Fisher's exact test, binomial intervals, binned success curves, reports.
add_library(rcap_stats
  binning.cc
  fisher.cc
  intervals.cc
  gate.cc
  report.cc
  condition_table.cc
)
add_library(rcap::stats ALIAS rcap_stats)
target_include_directories(rcap_stats PUBLIC ${PROJECT_SOURCE_DIR})
# rcap::sim for the counter-based RNG (planner/sim/random.h) and OpenMP; Boost.Math is header-only.
target_link_libraries(rcap_stats PUBLIC rcap_planner PRIVATE Boost::headers)

add_executable(rcap-stats apps/rcap_stats.cc)
target_link_libraries(rcap-stats PRIVATE rcap_stats rcap_evaluator Boost::program_options)
