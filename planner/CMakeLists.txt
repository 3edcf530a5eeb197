# rcap simulation core: models, controller, references, IK, scenarios, particles.
add_library(rcap_sim
  sim/controller.cc
  sim/ik.cc
  sim/mujoco_handle.cc
  sim/particles.cc
  sim/random.cc
  sim/reference.cc
  sim/scenario.cc
  sim/scenario_report.cc
  sim/nominal_insertion.cc
  sim/atomic_file.cc
  sim/belief.cc
)
add_library(rcap::sim ALIAS rcap_sim)
target_include_directories(rcap_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rcap_sim PUBLIC mujoco::mujoco Eigen3::Eigen OpenMP::OpenMP_CXX
                               PRIVATE Boost::program_options)
target_compile_definitions(rcap_sim PRIVATE RCAP_DATA_DIR="${RCAP_DATA_DIR}")

add_library(rcap_version INTERFACE)
target_compile_definitions(rcap_version INTERFACE
  RCAP_VERSION="${PROJECT_VERSION}" RCAP_GIT_DESCRIBE="${RCAP_GIT_DESCRIBE}")

add_executable(rcap-scenario apps/rcap_scenario.cc)
target_link_libraries(rcap-scenario PRIVATE rcap_sim rcap_version Boost::program_options)

add_executable(rcap-simulate apps/rcap_simulate.cc)
target_link_libraries(rcap-simulate PRIVATE rcap_sim rcap_version Boost::program_options)

add_executable(rcap-bench-propagate bench/bench_propagate.cc)
target_link_libraries(rcap-bench-propagate PRIVATE rcap_sim Boost::program_options)

# Planners: the expansive-tree search over particle beliefs (EST, B-EST, MB-EST).
add_library(rcap_planner est/planner.cc est/assembly.cc io/h5.cc io/plan_file.cc io/csv.cc)
add_library(rcap::planner ALIAS rcap_planner)
target_link_libraries(rcap_planner PUBLIC rcap_sim hdf5::hdf5)

add_executable(rcap-plan apps/rcap_plan.cc)
target_link_libraries(rcap-plan PRIVATE rcap_planner rcap_version Boost::program_options)

add_executable(rcap-export apps/rcap_export.cc)
target_link_libraries(rcap-export PRIVATE rcap_planner Boost::program_options)

add_executable(rcap-probe tools/probe.cc)
target_link_libraries(rcap-probe PRIVATE rcap_sim)
