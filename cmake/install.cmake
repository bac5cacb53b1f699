# Installation and the CMake package: find_package(midhmi CONFIG REQUIRED)
include(CMakePackageConfigHelpers)

set(MIDHMI_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/midhmi)

install(TARGETS midhmi_runtime midhmi_tools midhmi EXPORT midhmiTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/midhmi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/midhmi/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/midhmi)
if(MIDHMI_BUILD_CLI)
  install(TARGETS midhmi_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY protocols/ DESTINATION ${CMAKE_INSTALL_DATADIR}/midhmi/protocols FILES_MATCHING PATTERN "*.json")
if(EXISTS ${PROJECT_SOURCE_DIR}/models)
  install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/midhmi/models FILES_MATCHING PATTERN "*.safetensors")
endif()

install(EXPORT midhmiTargets NAMESPACE midhmi:: DESTINATION ${MIDHMI_CMAKE_DIR})
configure_package_config_file(cmake/midhmiConfig.cmake.in
  ${PROJECT_BINARY_DIR}/midhmiConfig.cmake INSTALL_DESTINATION ${MIDHMI_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/midhmiConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/midhmiConfig.cmake ${PROJECT_BINARY_DIR}/midhmiConfigVersion.cmake
  DESTINATION ${MIDHMI_CMAKE_DIR})
