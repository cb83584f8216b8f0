add_executable(sonar
  agent_commands.cpp
  agent_config_io.cpp
  bench_all.cpp
  agent_factory.cpp
  distributed.cpp
  episode_recorder.cpp
  eval_commands.cpp
  main.cpp
  tpm_commands.cpp
  map_commands.cpp
  perceive_commands.cpp
  perception_config_io.cpp
  perception_server.cpp
  procthor_commands.cpp
  render_commands.cpp
  scene_commands.cpp
  yaml_settings.cpp)
target_link_libraries(sonar PRIVATE sonar::eval sonar::perception sonar::mapping sonar::prediction sonar::viz sonar::sim CLI11::CLI11 sonar_warnings)
target_compile_definitions(sonar PRIVATE SONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sonar PRIVATE opencv_imgproc yaml-cpp PkgConfig::CPP_HTTPLIB)

# Open MPI (optional): `sonar eval --mpi` under mpirun (docs/cluster.md).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(sonar PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sonar PRIVATE SONAR_WITH_MPI=1)
  message(STATUS "sonar: MPI found (${MPI_CXX_VERSION}): sonar eval --mpi is built")
else()
  message(STATUS "sonar: MPI not found: sonar eval --mpi is not built")
endif()
