# The default furniture priors are compiled in, so the binary needs no data files.
file(READ ${PROJECT_SOURCE_DIR}/data/priors/room_objects.yaml SONAR_PRIORS_YAML)
file(READ ${PROJECT_SOURCE_DIR}/data/priors/mp3d.yaml SONAR_MP3D_PRIORS_YAML)
configure_file(embedded_priors.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_priors.cpp @ONLY)
# So is the ProcTHOR asset and object type table (data/procthor/, Apache-2.0).
file(READ ${PROJECT_SOURCE_DIR}/data/procthor/assets.tsv SONAR_PROCTHOR_ASSETS)
file(READ ${PROJECT_SOURCE_DIR}/data/procthor/object_types.tsv SONAR_PROCTHOR_TYPES)
configure_file(embedded_procthor.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_procthor.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/data/priors/room_objects.yaml
  ${PROJECT_SOURCE_DIR}/data/priors/mp3d.yaml
  ${PROJECT_SOURCE_DIR}/data/procthor/assets.tsv
  ${PROJECT_SOURCE_DIR}/data/procthor/object_types.tsv)

find_package(embree 3 REQUIRED)

add_library(sonar_sim
  agent_body.cpp
  floor_plan.cpp
  frame_io.cpp
  furnisher.cpp
  geodesic.cpp
  house_generator.cpp
  house_priors.cpp
  navigability.cpp
  procthor_import.cpp
  renderer.cpp
  scene.cpp
  scene_check.cpp
  scene_io.cpp
  scene_mesh.cpp
  simulator.cpp
  topdown.cpp
  view_points.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_priors.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_procthor.cpp)
add_library(sonar::sim ALIAS sonar_sim)
target_link_libraries(sonar_sim
  PUBLIC sonar::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp embree Threads::Threads sonar_warnings)
