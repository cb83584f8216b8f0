add_library(sonar_policy
  dar_scorer.cpp
  floor_exits.cpp
  navigation_map.cpp
  phase_approach.cpp
  phase_change_floor.cpp
  phase_end_game.cpp
  phase_explore.cpp
  phase_recover.cpp
  phase_verify.cpp
  random_agent.cpp
  sonar_agent.cpp
  target_locker.cpp)
add_library(sonar::policy ALIAS sonar_policy)
target_link_libraries(sonar_policy
  PUBLIC sonar::core sonar::perception sonar::mapping sonar::planning sonar::prediction
  PRIVATE sonar_warnings)
