# The Python package `midhmi` (docs/python.md): the extension midhmi._midhmi
# (src/python/, pybind11) and the pure-Python modules (python/midhmi/),
# assembled in ${PROJECT_BINARY_DIR}/python/midhmi, so that
# PYTHONPATH=build/python imports it from the build tree, and installed by
# `cmake --install` where Debian's Python finds it. Built when Python 3's
# development files and pybind11 are found (Debian: python3-dev,
# pybind11-dev; scripts/install-deps.sh installs them).
option(MIDHMI_PYTHON "Build the Python package midhmi (needs python3-dev and pybind11-dev)" ON)
set(MIDHMI_PYTHON_BUILT OFF)
if(MIDHMI_PYTHON)
  # Debian's interpreter, where python3-numpy and python3-torch live, unless
  # another is named (-DPython3_EXECUTABLE=...).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_Development.Module_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
    message(STATUS "midhmi: the Python package is not built: it needs Python 3's development files and pybind11 "
                   "(python3-dev, pybind11-dev: scripts/install-deps.sh)")
  else()
    set(MIDHMI_PYTHON_BUILT ON)
  endif()
endif()

if(MIDHMI_PYTHON_BUILT)
  set(MIDHMI_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
  # Debian's Python reads /usr/lib/python3/dist-packages and, for any other
  # prefix, <prefix>/lib/python3.X/dist-packages; other Pythons site-packages.
  if(Python3_SITEARCH MATCHES "dist-packages$")
    if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
      set(default_dir lib/python3/dist-packages)
    else()
      set(default_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
    endif()
  else()
    set(default_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
  endif()
  set(MIDHMI_PYTHON_INSTALL_DIR ${default_dir} CACHE STRING "Where `cmake --install` puts the package midhmi, relative to the prefix")

  file(GLOB MIDHMI_PYTHON_EXTENSION_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/python/*.cpp)
  pybind11_add_module(midhmi_python MODULE NO_EXTRAS ${MIDHMI_PYTHON_EXTENSION_SOURCES})
  target_link_libraries(midhmi_python PRIVATE midhmi::midhmi)
  target_compile_options(midhmi_python PRIVATE ${MIDHMI_WARNINGS})
  # Installed, the extension finds the libraries by its own place.
  file(RELATIVE_PATH libdir_from_package ${CMAKE_INSTALL_PREFIX}/${MIDHMI_PYTHON_INSTALL_DIR}/midhmi
       ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
  set_target_properties(midhmi_python PROPERTIES
    OUTPUT_NAME _midhmi
    LIBRARY_OUTPUT_DIRECTORY ${MIDHMI_PYTHON_BUILD_DIR}/midhmi
    INSTALL_RPATH "$ORIGIN/${libdir_from_package}")

  # The pure-Python modules beside it (copied again whenever one changes).
  file(GLOB_RECURSE MIDHMI_PYTHON_MODULES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/python
       ${PROJECT_SOURCE_DIR}/python/midhmi/*.py)
  foreach(module IN LISTS MIDHMI_PYTHON_MODULES)
    configure_file(${PROJECT_SOURCE_DIR}/python/${module} ${MIDHMI_PYTHON_BUILD_DIR}/${module} COPYONLY)
  endforeach()

  install(TARGETS midhmi_python LIBRARY DESTINATION ${MIDHMI_PYTHON_INSTALL_DIR}/midhmi)
  install(DIRECTORY python/midhmi/ DESTINATION ${MIDHMI_PYTHON_INSTALL_DIR}/midhmi
          FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
endif()

# The package's tests (pytest, tests/python/): they skip (77) with a message
# where the extension was not built or pytest or PyTorch is missing.
if(MIDHMI_BUILD_TESTS AND MIDHMI_SYSTEM_PYTHON AND TARGET midhmi_cli)
  set(env MIDHMI_PYTHON_BUILT=${MIDHMI_PYTHON_BUILT} PYTHONPATH=${PROJECT_BINARY_DIR}/python
      MIDHMI_CLI=$<TARGET_FILE:midhmi_cli> MIDHMI_BUILD_DIR=${PROJECT_BINARY_DIR} MIDHMI_CMAKE=${CMAKE_COMMAND})
  add_test(NAME python_package
    COMMAND ${CMAKE_COMMAND} -E env ${env} ${MIDHMI_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/python/run_pytest.py -m "not ddp")
  set_tests_properties(python_package PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK build_install)
  add_test(NAME python_torch_ddp
    COMMAND ${CMAKE_COMMAND} -E env ${env} ${MIDHMI_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/python/run_pytest.py --torch -m ddp)
  set_tests_properties(python_torch_ddp PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
