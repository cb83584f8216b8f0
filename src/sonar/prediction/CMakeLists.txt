# The only module that includes libtorch (DESIGN.md §3); its public headers stay torch-free.
find_package(Torch REQUIRED)

add_library(sonar_prediction
  map_encoding.cpp
  target_prediction_module.cpp)
add_library(sonar::prediction ALIAS sonar_prediction)
target_link_libraries(sonar_prediction
  PUBLIC sonar::core sonar::mapping
  PRIVATE ${TORCH_LIBRARIES} sonar_warnings)
