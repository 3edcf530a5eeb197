include(GoogleTest)

# One executable per source directory, mirroring the source layout.
add_executable(rcap_sim_tests
  planner/sim/controller_test.cc
  planner/sim/ik_test.cc
  planner/sim/particles_test.cc
  planner/sim/peg_physics_test.cc
  planner/sim/random_test.cc
  planner/sim/reference_test.cc
  planner/sim/scenario_test.cc
)
target_link_libraries(rcap_sim_tests PRIVATE rcap_sim GTest::gtest_main)
target_compile_definitions(rcap_sim_tests PRIVATE
  RCAP_SCENARIO_EXE="$<TARGET_FILE:rcap-scenario>"
  RCAP_TEST_DATA_DIR="${RCAP_DATA_DIR}")
add_dependencies(rcap_sim_tests rcap-scenario)
gtest_discover_tests(rcap_sim_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2")
add_executable(rcap_planner_tests
  planner/est/planner_test.cc
  planner/est/peg_planning_test.cc
  planner/io/plan_file_test.cc
)
target_link_libraries(rcap_planner_tests PRIVATE rcap_planner GTest::gtest_main)
target_compile_definitions(rcap_planner_tests PRIVATE
  RCAP_PLAN_EXE="$<TARGET_FILE:rcap-plan>"
  RCAP_EXPORT_EXE="$<TARGET_FILE:rcap-export>"
  RCAP_TEST_DATA_DIR="${RCAP_DATA_DIR}")
add_dependencies(rcap_planner_tests rcap-plan rcap-export)
gtest_discover_tests(rcap_planner_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2")

add_subdirectory(stats)

add_executable(rcap_evaluator_tests
  evaluator/replay_test.cc
  evaluator/outcome_file_test.cc
)
target_link_libraries(rcap_evaluator_tests PRIVATE rcap_evaluator GTest::gtest_main)
target_compile_definitions(rcap_evaluator_tests PRIVATE
  RCAP_PLAN_EXE="$<TARGET_FILE:rcap-plan>"
  RCAP_EVALUATE_EXE="$<TARGET_FILE:rcap-evaluate>"
  RCAP_TEST_DATA_DIR="${RCAP_DATA_DIR}")
add_dependencies(rcap_evaluator_tests rcap-plan rcap-evaluate)
gtest_discover_tests(rcap_evaluator_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2")
