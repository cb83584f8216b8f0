add_library(sonar_policy
  random_agent.cpp)
add_library(sonar::policy ALIAS sonar_policy)
target_link_libraries(sonar_policy
  PUBLIC sonar::core
  PRIVATE sonar_warnings)
