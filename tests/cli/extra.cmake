# The argument parser is the CLI's own (src/cli, not the library): its
# in-process tests compile it in.
target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/args.cpp)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
