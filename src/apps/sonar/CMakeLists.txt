add_executable(sonar
  eval_commands.cpp
  main.cpp
  map_commands.cpp
  perceive_commands.cpp
  render_commands.cpp
  scene_commands.cpp)
target_link_libraries(sonar PRIVATE sonar::eval sonar::perception sonar::mapping sonar::viz sonar::sim CLI11::CLI11 sonar_warnings)
