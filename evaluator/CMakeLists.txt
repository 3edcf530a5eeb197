# rcap replay evaluator: plans executed open loop under drawn parameters, outcomes in HDF5.
# Reads plans through the file formats; does not link the search engine.
add_library(rcap_evaluator model_check.cc replay.cc)
add_library(rcap::evaluator ALIAS rcap_evaluator)
target_link_libraries(rcap_evaluator PUBLIC rcap_sim rcap_formats)

add_executable(rcap-evaluate apps/rcap_evaluate.cc)
target_link_libraries(rcap-evaluate PRIVATE rcap_evaluator rcap_version Boost::program_options)
