cmake_minimum_required(VERSION 3.21)
project(rcap VERSION 0.1.0 DESCRIPTION "Robust compliant assembly planning" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# MuJoCo is pinned: rcap's contact settings and state snapshots were measured on 2.2.2.
find_package(mujoco 2.2.2 EXACT REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Boost 1.71 REQUIRED COMPONENTS program_options)
find_package(HDF5 REQUIRED COMPONENTS C)

# Where the scenarios live; overridable at run time with RCAP_DATA_DIR.
set(RCAP_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH "rcap data directory")

execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE RCAP_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RCAP_GIT_DESCRIBE)
  set(RCAP_GIT_DESCRIBE "unknown")
endif()

add_subdirectory(planner)
add_subdirectory(stats)
add_subdirectory(evaluator)

# Optional: headless rendering (rcap-render) when OSMesa and libpng are installed.
find_package(PkgConfig)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMesa IMPORTED_TARGET osmesa)
endif()
find_package(PNG)
if(OSMesa_FOUND AND PNG_FOUND)
  set(RCAP_HAVE_RENDER ON)
  add_subdirectory(render)
else()
  set(RCAP_HAVE_RENDER OFF)
  message(STATUS "rcap-render not built: OSMesa (libosmesa6-dev) or libpng (libpng-dev) not found")
endif()

# Optional: the cross-check against OMPL (rcap-ompl-est) when OMPL is installed (Debian libompl-dev).
find_package(ompl QUIET)
if(OMPL_FOUND)
  set(RCAP_HAVE_OMPL ON)
  message(STATUS "rcap-ompl-est: building the OMPL cross-check against OMPL ${OMPL_VERSION}")
  add_subdirectory(ompl_bridge)
else()
  set(RCAP_HAVE_OMPL OFF)
  message(STATUS "rcap-ompl-est not built: OMPL (libompl-dev) not found")
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
