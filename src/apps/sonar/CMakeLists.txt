add_executable(sonar
  eval_commands.cpp
  main.cpp
  render_commands.cpp
  scene_commands.cpp)
target_link_libraries(sonar PRIVATE sonar::eval sonar::sim CLI11::CLI11 sonar_warnings)
