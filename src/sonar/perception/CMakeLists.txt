add_library(sonar_perception
  simulated_detector.cpp
  simulated_vlm.cpp)
add_library(sonar::perception ALIAS sonar_perception)
target_link_libraries(sonar_perception
  PUBLIC sonar::core
  PRIVATE sonar_warnings)
