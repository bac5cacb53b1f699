# ROS 2 topics over Eclipse Cyclone DDS (docs/ros2.md). Included once the
# runtime library target exists. The RIHS01 type hashes (src/online/ros2/ros2_type_hash.cpp)
# always build, with libsodium's SHA-256 (the library's one crypto library). The DDS sink
# (src/online/ros2/ros2_dds_*.cpp) builds only when Cyclone DDS is found,
# with the message types generated from src/online/ros2/ros2_messages.idl by
# Cyclone's idlc; otherwise src/online/ros2/ros2_publisher_unavailable.cpp
# stands in and says so. Cyclone and libsodium are private: a consumer's
# compile line never sees their headers.

option(MIDHMI_ROS2 "Build the ROS 2 sink when Cyclone DDS is found" ON)
if(MIDHMI_ROS2)
  find_package(CycloneDDS 0.10 CONFIG QUIET)
endif()

get_target_property(_midhmi_sources midhmi_runtime SOURCES)
if(MIDHMI_ROS2 AND CycloneDDS_FOUND)
  set(MIDHMI_HAS_ROS2 ON)
  message(STATUS "midhmi: ROS 2 sink on Cyclone DDS ${CycloneDDS_VERSION}")
  list(FILTER _midhmi_sources EXCLUDE REGEX "/src/online/ros2/ros2_publisher_unavailable\\.cpp$")
  # The wire types, generated at build time. No XTypes type information:
  # rmw_cyclonedds_cpp sends none, so endpoints match by type name, as in ROS 2.
  idlc_generate(TARGET midhmi_ros2_messages FILES ${PROJECT_SOURCE_DIR}/src/online/ros2/ros2_messages.idl NO_TYPE_INFO)
  get_target_property(_midhmi_idl_sources midhmi_ros2_messages INTERFACE_SOURCES)
  set_source_files_properties(${_midhmi_idl_sources} PROPERTIES COMPILE_OPTIONS "-w")
  target_link_libraries(midhmi_runtime PRIVATE CycloneDDS::ddsc midhmi_ros2_messages)
  target_include_directories(midhmi_runtime PRIVATE ${PROJECT_SOURCE_DIR}/src/online/ros2)
else()
  set(MIDHMI_HAS_ROS2 OFF)
  message(STATUS "midhmi: no ROS 2 sink (Cyclone DDS not found; scripts/install-deps.sh installs cyclonedds-dev)")
  list(FILTER _midhmi_sources EXCLUDE REGEX "/src/online/ros2/ros2_dds_[^/]*\\.cpp$")
endif()
set_property(TARGET midhmi_runtime PROPERTY SOURCES ${_midhmi_sources})
unset(_midhmi_sources)
