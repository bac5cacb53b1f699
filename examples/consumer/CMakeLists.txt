# A downstream project: how a robot-side application links midhmi's runtime
# after `cmake --install` (no Ceres, no training code).
cmake_minimum_required(VERSION 3.25)
project(midhmi_consumer LANGUAGES CXX)
# The package's version agrees with the installed tree's (make test checks).
if(MIDHMI_EXPECTED_VERSION)
  find_package(midhmi ${MIDHMI_EXPECTED_VERSION} EXACT CONFIG REQUIRED)
else()
  find_package(midhmi CONFIG REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE midhmi::runtime)
