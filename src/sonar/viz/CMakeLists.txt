add_library(sonar_viz
  detection_overlay.cpp)
add_library(sonar::viz ALIAS sonar_viz)
target_link_libraries(sonar_viz
  PUBLIC sonar::core opencv_core
  PRIVATE opencv_imgproc sonar_warnings)
