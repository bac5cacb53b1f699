# libFuzzer targets for every parser of midhmi (scripts/fuzz.sh builds and
# runs them; docs/protocols.md, "Fuzzing"). Configured only with
# -DMIDHMI_FUZZ=ON and clang.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MIDHMI_FUZZ needs clang for libFuzzer (configure with CC=clang CXX=clang++; scripts/fuzz.sh does)")
endif()

# The library is built with coverage instrumentation, so that libFuzzer
# steers into the parsers' branches, and with the sanitizers, which check
# them; UBSan findings stop the run instead of printing and going on.
set(MIDHMI_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
foreach(lib midhmi_runtime midhmi_tools)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${MIDHMI_FUZZ_SANITIZE})
  target_link_options(${lib} PRIVATE -fsanitize=address,undefined)
endforeach()

set(MIDHMI_FUZZ_TARGETS lpbus myo myo_bridge armband auth safetensors csv recording protocol command)
foreach(name IN LISTS MIDHMI_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${MIDHMI_FUZZ_SANITIZE} ${MIDHMI_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE midhmi::midhmi)
endforeach()

# The seed corpora, written by the library's own encoders and writers.
add_executable(fuzz_seeds make_seeds.cpp)
target_compile_options(fuzz_seeds PRIVATE ${MIDHMI_FUZZ_SANITIZE} ${MIDHMI_WARNINGS})
target_link_options(fuzz_seeds PRIVATE -fsanitize=address,undefined)
target_link_libraries(fuzz_seeds PRIVATE midhmi::midhmi)

add_custom_target(fuzz_all DEPENDS fuzz_seeds)
foreach(name IN LISTS MIDHMI_FUZZ_TARGETS)
  add_dependencies(fuzz_all fuzz_${name})
endforeach()
