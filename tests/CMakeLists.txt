find_package(GTest REQUIRED)
include(GoogleTest)

# Shared helpers for every test module (random rotations, data paths, temp
# dirs, serve fed by replay). The paths are compiled into one file, so that
# the other sources' compile lines do not depend on where the tree is.
add_library(midhmi_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/cli_loopback.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/headless_browser.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/fault_relay.cpp)
target_include_directories(midhmi_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(midhmi_test_support PUBLIC midhmi::midhmi GTest::gtest)
target_compile_definitions(midhmi_test_support PRIVATE
  MIDHMI_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  MIDHMI_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  MIDHMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MIDHMI_BINARY_DIR="${PROJECT_BINARY_DIR}"
  MIDHMI_CLI_PATH="$<$<TARGET_EXISTS:midhmi_cli>:$<TARGET_FILE:midhmi_cli>>")

# One test executable per module: tests/<module>/*.cpp -> test_<module>.
file(GLOB MIDHMI_TEST_MODULES LIST_DIRECTORIES true CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(REMOVE_ITEM MIDHMI_TEST_MODULES support fixtures CMakeLists.txt)
foreach(module IN LISTS MIDHMI_TEST_MODULES)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module})
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE midhmi::midhmi midhmi_test_support GTest::gtest_main GTest::gmock)
  target_compile_options(test_${module} PRIVATE ${MIDHMI_WARNINGS})
  if(TARGET midhmi_cli)
    add_dependencies(test_${module} midhmi_cli)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/extra.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/extra.cmake)
  endif()
  # The soak test measures serve's latency over a minute: nothing else runs beside it.
  set(serial)
  if(module STREQUAL "soak")
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS ${module} ${serial})
endforeach()

# One version everywhere: the CLI says the CMake project's (the CMake
# package's version file and every model file written carry the same, from
# the same definition; tests/cli/train_cli_test.cpp checks the model file).
if(TARGET midhmi_cli)
  add_test(NAME version_agrees COMMAND midhmi_cli --version)
  set_tests_properties(version_agrees PROPERTIES PASS_REGULAR_EXPRESSION "^midhmi ${PROJECT_VERSION}\n$" LABELS install)
endif()

# A downstream project builds against the installed package.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DVERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer_find_package PROPERTIES LABELS install TIMEOUT 600 RESOURCE_LOCK build_install)

# midhmi.torch (python/midhmi/torch) against the C++ side: strict loading of trained and
# default model files, outputs against `midhmi infer`. Debian's interpreter
# (where python3-torch lives); skipped (77) without PyTorch.
find_program(MIDHMI_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MIDHMI_SYSTEM_PYTHON AND TARGET midhmi_cli)
  add_test(NAME python_midhmi_torch
    COMMAND ${CMAKE_COMMAND} -E env MIDHMI_CLI=$<TARGET_FILE:midhmi_cli>
      ${MIDHMI_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/python/tests/run_tests.py)
  set_tests_properties(python_midhmi_torch PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# Every public declaration of the runtime library's headers is documented:
# Doxygen (docs/Doxyfile) warns about any that is not, and about broken doc
# comments. Skipped (77) without doxygen.
# Every #include "midhmi/..." of the library follows docs/architecture.md's module table.
if(MIDHMI_SYSTEM_PYTHON)
  add_test(NAME include_directions COMMAND ${MIDHMI_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check-includes.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(include_directions PROPERTIES LABELS docs)
endif()

add_test(NAME api_docs COMMAND ${PROJECT_SOURCE_DIR}/scripts/api-docs.sh --check ${CMAKE_CURRENT_BINARY_DIR}/api_docs)
set_tests_properties(api_docs PROPERTIES LABELS docs SKIP_RETURN_CODE 77 TIMEOUT 300)
