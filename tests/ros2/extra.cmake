# The DDS tests subscribe and publish with Cyclone DDS themselves and use the
# generated message types; without Cyclone they skip, saying why. With
# eProsima Fast DDS (Debian's libfastrtps-dev, the DDS of ROS 2's default
# middleware) one more test checks that the two interoperate.
if(MIDHMI_HAS_ROS2)
  target_link_libraries(test_ros2 PRIVATE CycloneDDS::ddsc midhmi_ros2_messages)
  target_compile_definitions(test_ros2 PRIVATE MIDHMI_TEST_CYCLONE=1)
  find_package(fastrtps CONFIG QUIET)
  if(fastrtps_FOUND)
    message(STATUS "midhmi: test_ros2 checks interoperation with Fast DDS ${fastrtps_VERSION}")
    target_link_libraries(test_ros2 PRIVATE fastrtps)
    target_compile_definitions(test_ros2 PRIVATE MIDHMI_TEST_FASTDDS=1)
  endif()
endif()
