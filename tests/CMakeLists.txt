include(GoogleTest)

# One test binary per module; each test case becomes a ctest entry.
function(sonar_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main sonar_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SONAR_BINARY="$<TARGET_FILE:sonar>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

sonar_test(core_test
  SOURCES core/rng_test.cpp core/geometry_test.cpp core/grid_geometry_test.cpp
          core/json_reader_test.cpp core/categories_test.cpp core/error_test.cpp
  LIBS sonar::core)

sonar_test(sim_test
  SOURCES sim/scene_io_test.cpp sim/geodesic_test.cpp sim/navigability_test.cpp
          sim/house_generator_test.cpp sim/view_points_test.cpp sim/house_priors_test.cpp
          sim/renderer_test.cpp sim/agent_body_test.cpp sim/simulator_test.cpp
          sim/procthor_import_test.cpp sim/floors_test.cpp
  LIBS sonar::sim)

sonar_test(cli_test
  SOURCES apps/cli_test.cpp apps/perception_cli_test.cpp
  LIBS sonar::sim sonar::prediction)
add_dependencies(cli_test sonar)

sonar_test(eval_test
  SOURCES eval/metrics_test.cpp eval/dataset_test.cpp eval/runner_test.cpp
          eval/comparison_test.cpp
  LIBS sonar::eval)

sonar_test(perception_test
  SOURCES perception/perception_test.cpp perception/perception_protocol_test.cpp
          perception/detection_metrics_test.cpp perception/realistic_detector_test.cpp
          perception/protocol_fuzz_test.cpp perception/http_backends_test.cpp
  LIBS sonar::perception sonar::sim PkgConfig::CPP_HTTPLIB)

sonar_test(mapping_test
  SOURCES mapping/fusion_map_builder_test.cpp
  LIBS sonar::mapping sonar::sim)

sonar_test(prediction_test
  SOURCES prediction/tpm_test.cpp
  LIBS sonar::prediction)

sonar_test(planning_test
  SOURCES planning/grid_planner_test.cpp
  LIBS sonar::planning)

sonar_test(policy_test
  SOURCES policy/dar_scorer_test.cpp policy/sonar_agent_test.cpp policy/agent_phases_test.cpp
    policy/floors_test.cpp
  LIBS sonar::policy sonar::sim sonar::eval)

sonar_test(viz_test
  SOURCES viz/viz_test.cpp
  LIBS sonar::viz opencv_videoio)
