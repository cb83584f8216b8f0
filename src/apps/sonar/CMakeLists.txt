add_executable(sonar
  eval_commands.cpp
  main.cpp
  perceive_commands.cpp
  render_commands.cpp
  scene_commands.cpp)
target_link_libraries(sonar PRIVATE sonar::eval sonar::perception sonar::viz sonar::sim CLI11::CLI11 sonar_warnings)
