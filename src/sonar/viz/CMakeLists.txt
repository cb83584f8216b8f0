add_library(sonar_viz
  detection_overlay.cpp
  map_images.cpp
  step_panel.cpp
  video_writer.cpp)
add_library(sonar::viz ALIAS sonar_viz)
target_link_libraries(sonar_viz
  PUBLIC sonar::core sonar::mapping opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio Threads::Threads sonar_warnings)
