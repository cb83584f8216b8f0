add_library(sonar_core
  categories.cpp
  error.cpp
  geometry.cpp
  grid_geometry.cpp
  gzip_io.cpp
  json_reader.cpp
  rng.cpp)
add_library(sonar::core ALIAS sonar_core)
target_include_directories(sonar_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sonar_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ZLIB::ZLIB sonar_warnings)
