add_library(sonar_planning
  grid_planner.cpp
  local_planner.cpp)
add_library(sonar::planning ALIAS sonar_planning)
target_link_libraries(sonar_planning
  PUBLIC sonar::core
  PRIVATE sonar_warnings)
