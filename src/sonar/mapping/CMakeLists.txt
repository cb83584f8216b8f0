add_library(sonar_mapping
  fusion_map_builder.cpp
  stair_cues.cpp)
add_library(sonar::mapping ALIAS sonar_mapping)
target_link_libraries(sonar_mapping
  PUBLIC sonar::core
  PRIVATE sonar_warnings)
