# The cross-check against OMPL (docs/PERFORMANCE.md): rcap's EST components wrapped in OMPL's control
# interfaces, solved by ompl::control::EST. Optional: built when OMPL is found (scripts/setup.sh installs
# Debian's libompl-dev 1.5.2). Uses the engine layer (and below); no other target uses it
# (docs/ARCHITECTURE.md).
add_library(rcap_ompl_bridge est_bridge.cc)
add_library(rcap::ompl_bridge ALIAS rcap_ompl_bridge)
target_include_directories(rcap_ompl_bridge SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
# libompl itself only: OMPL_LIBRARIES also names the Boost and ODE development libraries OMPL was built
# with, which libompl.so already depends on (Debian's libompl-dev does not install their -dev packages).
list(GET OMPL_LIBRARIES 0 RCAP_OMPL_LIBRARY)
target_link_libraries(rcap_ompl_bridge PUBLIC rcap_planner ${RCAP_OMPL_LIBRARY})

add_executable(rcap-ompl-est apps/rcap_ompl_est.cc)
target_link_libraries(rcap-ompl-est PRIVATE rcap_ompl_bridge rcap_version Boost::program_options)
# Debian's ompl/config.h leaves OMPL_VERSION empty; the CMake package has it.
target_compile_definitions(rcap-ompl-est PRIVATE RCAP_OMPL_VERSION="${OMPL_VERSION}")
