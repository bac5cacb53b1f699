# The console's tests talk to its server with cpp-httplib's client.
target_link_libraries(test_online PRIVATE PkgConfig::HTTPLIB)
