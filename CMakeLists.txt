cmake_minimum_required(VERSION 3.25)
project(midhmi VERSION 0.1.0 DESCRIPTION "Multimodal hand-intention decoding for teleoperation" LANGUAGES C CXX)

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

set(MIDHMI_WARNINGS -Wall -Wextra -Wpedantic)
if(MIDHMI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library: headers (most of midhmi) plus the parts better compiled
# (Ceres, HDF5, sockets). Shared, so that its private dependencies (Ceres,
# HDF5) never reach a consumer's compile line.
file(GLOB_RECURSE MIDHMI_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER MIDHMI_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(midhmi SHARED ${MIDHMI_LIB_SOURCES})
add_library(midhmi::midhmi ALIAS midhmi)
target_compile_features(midhmi PUBLIC cxx_std_20)
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/midhmi/version.hpp @ONLY)
target_include_directories(midhmi PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(midhmi
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Ceres::ceres HDF5::HDF5)
target_compile_options(midhmi PRIVATE ${MIDHMI_WARNINGS})
if(MIDHMI_NATIVE)
  target_compile_options(midhmi PUBLIC -march=native)
  # GCC 12's AVX-512 intrinsics raise false -Wmaybe-uninitialized and
  # -Wuninitialized warnings wherever Eigen inlines them (GCC bug 105593,
  # fixed in GCC 13). They are silenced where they arise, on the
  # intrinsics' own lines, by reading the intrinsics first through
  # core/gcc12_intrinsics.hpp (in this library and in every consumer),
  # rather than giving up AVX-512, on which the networks train about 25 %
  # faster (docs/performance.md).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(midhmi PUBLIC "$<$<COMPILE_LANGUAGE:CXX>:SHELL:-include midhmi/core/gcc12_intrinsics.hpp>")
  endif()
endif()
set_target_properties(midhmi PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Where the default models are looked for: on that one file's compile line,
# so that the others do not depend on where the tree is.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/models/default_model.cpp PROPERTIES COMPILE_DEFINITIONS
  "MIDHMI_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";MIDHMI_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/midhmi\"")

if(MIDHMI_BUILD_CLI)
  file(GLOB MIDHMI_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
  add_executable(midhmi_cli ${MIDHMI_CLI_SOURCES})
  set_target_properties(midhmi_cli PROPERTIES OUTPUT_NAME midhmi)
  target_link_libraries(midhmi_cli PRIVATE midhmi::midhmi)
  target_compile_options(midhmi_cli PRIVATE ${MIDHMI_WARNINGS})
endif()

# Installed binaries find libmidhmi next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(midhmi PROPERTIES INSTALL_RPATH "$ORIGIN")
if(MIDHMI_BUILD_CLI)
  set_target_properties(midhmi_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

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
