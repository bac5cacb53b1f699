# The console's browser tests also ask its server directly, with cpp-httplib's client.
target_link_libraries(test_console PRIVATE PkgConfig::HTTPLIB)
