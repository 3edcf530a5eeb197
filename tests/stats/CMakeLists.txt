# Tests of stats/, mirroring its layout; the CLI test runs the built rcap-stats.
add_executable(rcap_stats_tests
  apps/rcap_stats_test.cc
  binning_test.cc
  fisher_test.cc
  intervals_test.cc
  report_test.cc
)
target_link_libraries(rcap_stats_tests PRIVATE rcap_stats Boost::headers GTest::gtest_main)
target_compile_definitions(rcap_stats_tests PRIVATE RCAP_STATS_EXE="$<TARGET_FILE:rcap-stats>")
add_dependencies(rcap_stats_tests rcap-stats)
gtest_discover_tests(rcap_stats_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
