# Tests of stats/, mirroring its layout; the CLI test runs the built rcap-stats.
rcap_test_suite(rcap_stats_tests LIBS rcap_stats rcap_formats Boost::headers EXES rcap-stats SOURCES
  apps/rcap_stats_test.cc
  binning_test.cc
  bootstrap_test.cc
  condition_table_test.cc
  fisher_test.cc
  gate_test.cc
  report_test.cc
)
