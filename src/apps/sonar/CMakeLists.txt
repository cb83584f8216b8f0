# How an agent is set up from options and settings files: shared by the CLI and the Python
# module (python/), which is why it is a library of its own.
add_library(sonar_agent_setup STATIC
  agent_config_io.cpp
  agent_factory.cpp
  perception_config_io.cpp
  yaml_settings.cpp)
target_include_directories(sonar_agent_setup PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sonar_agent_setup
  PUBLIC sonar::eval sonar::perception sonar::prediction sonar::sim CLI11::CLI11
  PRIVATE yaml-cpp sonar_warnings)
target_compile_definitions(sonar_agent_setup PRIVATE SONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sonar
  agent_commands.cpp
  bench_all.cpp
  distributed.cpp
  episode_recorder.cpp
  eval_commands.cpp
  main.cpp
  tpm_commands.cpp
  map_commands.cpp
  perceive_commands.cpp
  perception_server.cpp
  procthor_commands.cpp
  render_commands.cpp
  scene_commands.cpp)
target_link_libraries(sonar PRIVATE sonar_agent_setup sonar::eval sonar::perception sonar::mapping sonar::prediction sonar::viz sonar::sim CLI11::CLI11 sonar_warnings)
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
