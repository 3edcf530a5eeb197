# rcap rendering: replays drawn headless with MuJoCo's renderer on OSMesa, PNG frames (libpng), videos
# (ffmpeg at run time) and part-tip traces. Optional: built when OSMesa and libpng are found
# (scripts/setup.sh installs them, so CI always builds it). Uses sim, formats and the evaluator; no
# other target uses it (docs/ARCHITECTURE.md).
add_library(rcap_render render.cc)
add_library(rcap::render ALIAS rcap_render)
# No -lGL: libmujoco resolves the GL functions at run time, and they come from libOSMesa.
target_link_libraries(rcap_render PUBLIC rcap_evaluator PRIVATE PkgConfig::OSMesa PNG::PNG)

add_executable(rcap-render apps/rcap_render.cc)
target_link_libraries(rcap-render PRIVATE rcap_render rcap_version Boost::program_options)
