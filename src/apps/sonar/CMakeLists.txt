add_executable(sonar
  main.cpp
  render_commands.cpp
  scene_commands.cpp)
target_link_libraries(sonar PRIVATE sonar::sim CLI11::CLI11 sonar_warnings)
