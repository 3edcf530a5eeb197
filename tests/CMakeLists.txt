include(GoogleTest)

# rcap_test_suite(NAME LIBS <libs> SOURCES <files> [EXES <targets whose paths the tests need>])
# One GoogleTest executable per source directory, mirroring the source layout. Each EXES target is
# passed as RCAP_<TARGET>_EXE (rcap-plan -> RCAP_PLAN_EXE) and built before the suite.
function(rcap_test_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES;EXES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RCAP_TEST_DATA_DIR="${RCAP_DATA_DIR}" RCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(exe ${ARG_EXES})
    string(REGEX REPLACE "^rcap-" "" short ${exe})
    string(TOUPPER ${short} upper)
    string(REPLACE "-" "_" upper ${upper})
    target_compile_definitions(${name} PRIVATE RCAP_${upper}_EXE="$<TARGET_FILE:${exe}>")
    add_dependencies(${name} ${exe})
  endforeach()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2")
endfunction()

rcap_test_suite(rcap_base_tests LIBS rcap_base Boost::headers SOURCES
  planner/base/csv_test.cc
  planner/base/intervals_test.cc
  planner/base/model_params_test.cc
  planner/base/random_test.cc
  planner/base/reference_test.cc
  planner/base/shard_test.cc
  planner/base/utf8_test.cc
)

rcap_test_suite(rcap_sim_tests LIBS rcap_sim EXES rcap-scenario rcap-simulate SOURCES
  planner/apps/rcap_simulate_test.cc
  planner/sim/assess_test.cc
  planner/sim/belief_test.cc
  planner/sim/controller_test.cc
  planner/sim/elastic_physics_test.cc
  planner/sim/gear_physics_test.cc
  planner/sim/puzzle_physics_test.cc
  planner/sim/ik_test.cc
  planner/sim/model_source_test.cc
  planner/sim/particles_test.cc
  planner/sim/peg_physics_test.cc
  planner/sim/scenario_test.cc
  support/ini_edit_test.cc
  support/mujoco_guard_test.cc
)

# The formats' tests make real plans with the planner (and the rcap-plan / rcap-export commands).
rcap_test_suite(rcap_formats_tests LIBS rcap_planner EXES rcap-plan rcap-export rcap-evaluate rcap-merge SOURCES
  planner/apps/rcap_export_test.cc
  planner/apps/rcap_plan_benchmark_log_test.cc
  planner/apps/rcap_plan_resume_test.cc
  planner/apps/rcap_plan_test.cc
  planner/io/format_version_test.cc
  planner/io/merge_test.cc
  planner/io/outcome_file_test.cc
  planner/io/plan_file_test.cc
  planner/io/provenance_test.cc
)

rcap_test_suite(rcap_planner_tests LIBS rcap_planner SOURCES
  planner/est/assembly_test.cc
  planner/est/planner_test.cc
  planner/est/peg_planning_test.cc
  planner/est/benchmark_planning_test.cc
  planner/est/robustness_test.cc
)

rcap_test_suite(rcap_evaluator_tests LIBS rcap_evaluator rcap_planner rcap_stats EXES rcap-plan rcap-evaluate rcap-stats SOURCES
  evaluator/replay_test.cc
  evaluator/robust_planning_test.cc
  evaluator/apps/rcap_evaluate_test.cc
)

# Bad input, faults and signals across every executable (docs/RELIABILITY.md).
# The optional executables join the list when they are built (RCAP_RENDER_EXE, RCAP_OMPL_EST_EXE).
set(RCAP_OPTIONAL_EXES "")
if(RCAP_HAVE_RENDER)
  list(APPEND RCAP_OPTIONAL_EXES rcap-render)
endif()
if(RCAP_HAVE_OMPL)
  list(APPEND RCAP_OPTIONAL_EXES rcap-ompl-est)
endif()
rcap_test_suite(rcap_reliability_tests LIBS rcap_formats
  EXES rcap-plan rcap-evaluate rcap-stats rcap-export rcap-scenario rcap-simulate rcap-bench-propagate rcap-probe
  rcap-merge ${RCAP_OPTIONAL_EXES}
  SOURCES reliability/bad_input_test.cc reliability/faults_test.cc)

add_subdirectory(stats)

# Rendering (optional, like rcap-render): the part's pixels against the simulation, and the command.
if(RCAP_HAVE_RENDER)
  rcap_test_suite(rcap_render_tests LIBS rcap_render EXES rcap-render rcap-plan rcap-evaluate SOURCES
    render/render_test.cc
    render/apps/rcap_render_test.cc
  )
endif()

# The OMPL cross-check (optional, like rcap-ompl-est): the adapter against rcap's own components.
if(RCAP_HAVE_OMPL)
  rcap_test_suite(rcap_ompl_bridge_tests LIBS rcap_ompl_bridge EXES rcap-ompl-est SOURCES
    ompl_bridge/est_bridge_test.cc
  )
endif()

# The study pipeline at smoke scale: plan -> evaluate -> stats -> report, with a figure (and, when
# rcap-render is built, the executions' filmstrips, their videos and the tip traces). The report's
# numbers (every method's row, Fisher p, ablation, named conditions) are recomputed from the outcomes
# files by tests/pipelines/check_report_numbers.py, which also requires every plan solved and replayed.
set(RCAP_SMOKE_RENDER_CHECKS "")
if(RCAP_HAVE_RENDER)
  set(RCAP_SMOKE_RENDER_CHECKS " && grep -q '^## Executions' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && test -s '${CMAKE_BINARY_DIR}/pipeline_smoke/report_executions_mbest_N3.png' && test -s '${CMAKE_BINARY_DIR}/pipeline_smoke/report_traces.png' && grep -q '^## Part-tip traces' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && ls '${CMAKE_BINARY_DIR}/pipeline_smoke/executions/'*/video.mp4 > /dev/null && ! grep -q 'Rendering unavailable' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md'")
endif()
add_test(NAME pipeline.smoke_report
  COMMAND bash -c "rm -rf '${CMAKE_BINARY_DIR}/pipeline_smoke' && make --no-print-directory -s -f pipelines/study.mk PRESET=smoke OUT='${CMAKE_BINARY_DIR}/pipeline_smoke' BIN='${CMAKE_BINARY_DIR}' && test -s '${CMAKE_BINARY_DIR}/pipeline_smoke/report_success_friction.png' && grep -q '^## Execution under model error' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^| est_N1 | 2 | 80 (40 per plan)' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^| best_N3 | 2 | 80 (40 per plan)' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^| mbest_N3 | 2 | 80 (40 per plan)' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^## Predicted vs measured robustness' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^| mbest_N3 | best_N3 | ' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && test -s '${CMAKE_BINARY_DIR}/pipeline_smoke/report_calibration.png' && test -s '${CMAKE_BINARY_DIR}/pipeline_smoke/report_planning.png' && test -s '${CMAKE_BINARY_DIR}/pipeline_smoke/report_ablation.png' && grep -q '^## Particle-count ablation' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^| lubricated_plastic | 0.1 | [0-9]*/6 ' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' && grep -q '^| \\*\\*all\\*\\* |' '${CMAKE_BINARY_DIR}/pipeline_smoke/report.md' ${RCAP_SMOKE_RENDER_CHECKS} && /usr/bin/python3 tests/pipelines/check_report_numbers.py '${CMAKE_BINARY_DIR}/pipeline_smoke' && ! ls '${CMAKE_BINARY_DIR}/pipeline_smoke/'*.tmp 2>/dev/null"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The suite pipeline on ELASTIC at smoke scale: replays over stiffness x damping, the heat map figure
# in the scenario's report, and the suite's index.
add_test(NAME pipeline.suite_smoke_elastic
  COMMAND bash -c "rm -rf '${CMAKE_BINARY_DIR}/pipeline_suite' && make --no-print-directory -s -f pipelines/suite.mk PRESET=smoke SCENARIOS=elastic OUT='${CMAKE_BINARY_DIR}/pipeline_suite' BIN='${CMAKE_BINARY_DIR}' && test -s '${CMAKE_BINARY_DIR}/pipeline_suite/elastic/report_heatmap.png' && grep -q '^## Success over stiffness x damping' '${CMAKE_BINARY_DIR}/pipeline_suite/elastic/report.md' && test $(grep -c '^est_N1,' '${CMAKE_BINARY_DIR}/pipeline_suite/elastic/heatmap_stiffness_damping.csv') -eq 256 && grep -q '^| elastic | est | 1 | 2/2 |' '${CMAKE_BINARY_DIR}/pipeline_suite/index.md' && ! ls '${CMAKE_BINARY_DIR}/pipeline_suite/elastic/'*.tmp 2>/dev/null"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Label no_asan: make asan-test skips them. They orchestrate rcap-plan, rcap-evaluate, rcap-stats,
# rcap-merge and rcap-render, each of which its command-line tests run under ASan (docs/TESTING.md,
# CI time).
set_tests_properties(pipeline.suite_smoke_elastic PROPERTIES
  ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2" TIMEOUT 900 LABELS no_asan)
set_tests_properties(pipeline.smoke_report PROPERTIES
  ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2" TIMEOUT 900 LABELS no_asan)

# The study pipeline's prerequisites: an edited MJCF file (scenario or robot) or a rebuilt binary re-runs
# what depends on it (make -q / -W on touched targets; nothing is planned).
add_test(NAME pipeline.dependencies
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/pipelines/dependencies_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline.dependencies PROPERTIES ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR}")

# The pipeline on a real one-node Slurm cluster (scripts/slurm_cluster.sh): sharded plans and replays,
# merged by dependent jobs, equal the local run; a failed shard is re-submitted alone (docs/SCALE.md).
# Not in the sanitizer build: it tests orchestration, whose binaries the other suites check under ASan.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME pipeline.slurm
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/pipelines/slurm_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(pipeline.slurm PROPERTIES
    ENVIRONMENT "RCAP_DATA_DIR=${RCAP_DATA_DIR};OMP_NUM_THREADS=2" TIMEOUT 900 RUN_SERIAL TRUE)
endif()

# The layers depend one way (docs/ARCHITECTURE.md).
add_test(NAME ci.layers COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/ci/check_layers.py ${PROJECT_SOURCE_DIR})

# The scheduled robustness workflow and the make target, preset and baseline it relies on.
add_test(NAME ci.robustness_workflow
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/ci/check_workflow.py ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})

# The report scripts' shared readers (reports/rcap_files.py) against reference values, through rcap-stats.
add_test(NAME reports.rcap_files
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/reports/rcap_files_test.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rcap-stats>)
