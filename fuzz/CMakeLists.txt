# libFuzzer targets (docs/hardening.md), built with SONAR_BUILD_FUZZERS=ON under Clang and run
# by `make fuzz FUZZ_SECONDS=N` on the corpora and dictionaries of fuzz/corpus and fuzz/dict.

# The YAML settings readers live in the app; the config fuzzer compiles them in.
add_library(sonar_fuzz_settings STATIC
  ${PROJECT_SOURCE_DIR}/src/apps/sonar/agent_config_io.cpp
  ${PROJECT_SOURCE_DIR}/src/apps/sonar/perception_config_io.cpp
  ${PROJECT_SOURCE_DIR}/src/apps/sonar/yaml_settings.cpp)
target_include_directories(sonar_fuzz_settings PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sonar_fuzz_settings PUBLIC sonar::policy sonar::perception yaml-cpp)

function(sonar_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} sonar_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY SONAR_FUZZERS ${name})
endfunction()

sonar_fuzzer(scene_fuzzer LIBS sonar::sim)
sonar_fuzzer(procthor_fuzzer LIBS sonar::sim)
sonar_fuzzer(dataset_fuzzer LIBS sonar::eval)
sonar_fuzzer(config_fuzzer LIBS sonar_fuzz_settings)
sonar_fuzzer(results_fuzzer LIBS sonar::eval)
sonar_fuzzer(tpm_samples_fuzzer LIBS sonar::prediction)
sonar_fuzzer(tpm_checkpoint_fuzzer LIBS sonar::prediction)
sonar_fuzzer(protocol_fuzzer LIBS sonar::perception)
