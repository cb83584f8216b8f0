add_library(sonar_perception
  base64.cpp
  detection_metrics.cpp
  http_backends.cpp
  http_transport.cpp
  label_checks.cpp
  perception_protocol.cpp
  simulated_detector.cpp
  simulated_vlm.cpp)
add_library(sonar::perception ALIAS sonar_perception)
target_link_libraries(sonar_perception
  PUBLIC sonar::core
  PRIVATE PkgConfig::CPP_HTTPLIB opencv_imgcodecs opencv_imgproc opencv_core sonar_warnings)
