# rcap's layers, one target each; dependencies point one way (docs/ARCHITECTURE.md):
#   rcap_base (no MuJoCo) -> rcap_sim (MuJoCo) ; rcap_base -> rcap_formats (HDF5)
#   rcap_sim + rcap_formats -> rcap_planner (search engine) ; -> rcap_evaluator (evaluator/)
#   rcap_base + rcap_formats -> rcap_stats (stats/)

# Base: MuJoCo-free utilities and the vocabulary every layer shares (random streams, CSV, atomic
# files, hashes, binomial intervals, the command line and progress lines, joint references, model
# parameters, verdicts).
add_library(rcap_base
  base/atomic_file.cc
  base/benchmark_log.cc
  base/csv.cc
  base/hash.cc
  base/intervals.cc
  base/random.cc
  base/reference.cc
  base/verdict.cc
)
add_library(rcap::base ALIAS rcap_base)
target_include_directories(rcap_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rcap_base PUBLIC Eigen3::Eigen PRIVATE Boost::headers)

# Simulation core: MuJoCo handles, controller, IK, scenarios, particles.
add_library(rcap_sim
  sim/assess.cc
  sim/belief.cc
  sim/controller.cc
  sim/ik.cc
  sim/model_source.cc
  sim/mujoco_handle.cc
  sim/nominal_insertion.cc
  sim/particles.cc
  sim/scenario.cc
  sim/scenario_report.cc
)
add_library(rcap::sim ALIAS rcap_sim)
target_link_libraries(rcap_sim PUBLIC rcap_base mujoco::mujoco Eigen3::Eigen OpenMP::OpenMP_CXX
                               PRIVATE Boost::program_options)
target_compile_definitions(rcap_sim PRIVATE RCAP_DATA_DIR="${RCAP_DATA_DIR}")

# File formats: HDF5 (RAII over the C API), the plans and outcomes files (schema and I/O only).
add_library(rcap_formats io/conditions.cc io/h5.cc io/merge.cc io/outcome_file.cc io/plan.cc io/plan_benchmark.cc io/plan_file.cc io/provenance.cc)
add_library(rcap::formats ALIAS rcap_formats)
target_link_libraries(rcap_formats PUBLIC rcap_base hdf5::hdf5)

# The search engine and its assembly components: EST, B-EST, MB-EST.
add_library(rcap_planner est/planner.cc est/assembly.cc est/assembly_progress.cc est/shorten.cc)
add_library(rcap::planner ALIAS rcap_planner)
target_link_libraries(rcap_planner PUBLIC rcap_sim rcap_formats)

add_library(rcap_version INTERFACE)
target_compile_definitions(rcap_version INTERFACE
  RCAP_VERSION="${PROJECT_VERSION}" RCAP_GIT_DESCRIBE="${RCAP_GIT_DESCRIBE}")

add_executable(rcap-scenario apps/rcap_scenario.cc)
target_link_libraries(rcap-scenario PRIVATE rcap_sim rcap_version Boost::program_options)

add_executable(rcap-simulate apps/rcap_simulate.cc)
target_link_libraries(rcap-simulate PRIVATE rcap_sim rcap_version Boost::program_options)

add_executable(rcap-bench-propagate bench/bench_propagate.cc)
target_link_libraries(rcap-bench-propagate PRIVATE rcap_sim rcap_version Boost::program_options)

add_executable(rcap-plan apps/rcap_plan.cc)
target_link_libraries(rcap-plan PRIVATE rcap_planner rcap_version Boost::program_options)

add_executable(rcap-export apps/rcap_export.cc)
target_link_libraries(rcap-export PRIVATE rcap_formats rcap_version Boost::program_options)

add_executable(rcap-merge apps/rcap_merge.cc)
target_link_libraries(rcap-merge PRIVATE rcap_formats rcap_version Boost::program_options)

add_executable(rcap-probe tools/probe.cc)
target_link_libraries(rcap-probe PRIVATE rcap_sim rcap_version Boost::headers)
