cmake_minimum_required(VERSION 3.25)
project(midhmi VERSION 0.2.0 DESCRIPTION "Multimodal hand-intention decoding for teleoperation" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MIDHMI_BUILD_CLI "Build the midhmi command-line tool" ON)
option(MIDHMI_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(MIDHMI_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(MIDHMI_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(MIDHMI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MIDHMI_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)
# The networks are matrix products: built for this CPU's vector units they
# run several times faster. The flag is PUBLIC so that code including the
# headers is compiled the same way (Eigen's alignment must agree across a
# program). Turn it off for binaries that must run on other CPUs.
option(MIDHMI_NATIVE "Optimise for this machine's CPU (-march=native), for the library and its consumers" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
# HMAC-SHA-256 of the authenticated links (src/drivers/hmac_sha256.cpp);
# libsodium ships no CMake package, Debian's has a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium>=1.0.18)
# The console's web server (src/online/console.cpp); Debian builds it as a
# shared library, with a pkg-config file.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)

set(MIDHMI_WARNINGS -Wall -Wextra -Wpedantic)
if(MIDHMI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Two libraries (docs/architecture.md, "Build targets"):
#  - midhmi::runtime, what a robot-side process links: the modules from
#    geometry to the online sessions and the Decoder (HDF5 inside);
#  - midhmi::tools, what builds and judges models: calibration (Ceres
#    inside), training, the simulator, the evaluations and the report.
# midhmi::midhmi is both. Shared, so that the private dependencies (Ceres,
# HDF5) never reach a consumer's compile line.
set(MIDHMI_RUNTIME_MODULES core geometry pose nn models signal io drivers transport online decoder)
set(MIDHMI_TOOLS_MODULES calib train sim eval report)
function(midhmi_module_sources out)
  set(sources)
  foreach(m IN LISTS ARGN)
    file(GLOB_RECURSE s CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${m}/*.cpp)
    list(APPEND sources ${s})
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()
midhmi_module_sources(MIDHMI_RUNTIME_SOURCES ${MIDHMI_RUNTIME_MODULES})
midhmi_module_sources(MIDHMI_TOOLS_SOURCES ${MIDHMI_TOOLS_MODULES})
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/midhmi/version.hpp @ONLY)

add_library(midhmi_runtime SHARED ${MIDHMI_RUNTIME_SOURCES})
add_library(midhmi::runtime ALIAS midhmi_runtime)
set_target_properties(midhmi_runtime PROPERTIES EXPORT_NAME runtime)
target_compile_features(midhmi_runtime PUBLIC cxx_std_20)
target_include_directories(midhmi_runtime PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(midhmi_runtime
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE HDF5::HDF5 PkgConfig::SODIUM PkgConfig::HTTPLIB)
include(cmake/console_page.cmake)  # the console's page, compiled in
# No implicit fused multiply-adds: GCC contracts a * b + c wherever the
# optimiser sees fit, so that moving a function between files or changing
# what gets inlined would change results in their last bits. With this,
# the same inputs give the same outputs bit for bit whatever the code's
# layout (the decode checksum test, the default models' rebuild); Eigen's
# kernels still use FMA instructions explicitly. PUBLIC, because the
# header-only parts are compiled in the consumer's code.
target_compile_options(midhmi_runtime PUBLIC -ffp-contract=off)
if(MIDHMI_NATIVE)
  target_compile_options(midhmi_runtime PUBLIC -march=native)
  # GCC 12's AVX-512 intrinsics raise false -Wmaybe-uninitialized and
  # -Wuninitialized warnings wherever Eigen inlines them (GCC bug 105593,
  # fixed in GCC 13). They are silenced where they arise, on the
  # intrinsics' own lines, by reading the intrinsics first through
  # core/gcc12_intrinsics.hpp (in this library and in every consumer),
  # rather than giving up AVX-512, on which the networks train about 25 %
  # faster (docs/performance.md). OFF: AVX2 at most.
  option(MIDHMI_AVX512 "Use AVX-512 where the CPU has it (with GCC 12, its false warnings silenced on the intrinsics' lines)" ON)
  if(NOT MIDHMI_AVX512)
    target_compile_options(midhmi_runtime PUBLIC -mno-avx512f)
  elseif(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(midhmi_runtime PUBLIC "$<$<COMPILE_LANGUAGE:CXX>:SHELL:-include midhmi/core/gcc12_intrinsics.hpp>")
  endif()
endif()
# Where the default models are looked for: on that one file's compile line,
# so that the others do not depend on where the tree is.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/models/default_model.cpp PROPERTIES COMPILE_DEFINITIONS
  "MIDHMI_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";MIDHMI_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/midhmi\"")

include(cmake/ros2.cmake)  # the ROS 2 sink of the online module, when Cyclone DDS is found

add_library(midhmi_tools SHARED ${MIDHMI_TOOLS_SOURCES})
add_library(midhmi::tools ALIAS midhmi_tools)
set_target_properties(midhmi_tools PROPERTIES EXPORT_NAME tools)
target_link_libraries(midhmi_tools PUBLIC midhmi_runtime PRIVATE Ceres::ceres HDF5::HDF5)

foreach(lib midhmi_runtime midhmi_tools)
  target_compile_options(${lib} PRIVATE ${MIDHMI_WARNINGS})
  set_target_properties(${lib} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
endforeach()

# Everything, for programs that train, evaluate and decode alike.
add_library(midhmi INTERFACE)
add_library(midhmi::midhmi ALIAS midhmi)
target_link_libraries(midhmi INTERFACE midhmi_runtime midhmi_tools)

if(MIDHMI_BUILD_CLI)
  file(GLOB MIDHMI_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
  add_executable(midhmi_cli ${MIDHMI_CLI_SOURCES})
  set_target_properties(midhmi_cli PROPERTIES OUTPUT_NAME midhmi)
  target_link_libraries(midhmi_cli PRIVATE midhmi::midhmi)
  target_compile_options(midhmi_cli PRIVATE ${MIDHMI_WARNINGS})
  # Installed, the CLI finds the libraries beside it.
  set_target_properties(midhmi_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

include(cmake/install.cmake)

if(MIDHMI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIDHMI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MIDHMI_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MIDHMI_FUZZ)
  add_subdirectory(fuzz)
endif()
include(cmake/python.cmake)
