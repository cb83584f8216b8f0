add_library(sonar_eval
  comparison.cpp
  dataset.cpp
  dataset_maker.cpp
  dataset_stats.cpp
  episode_session.cpp
  metrics.cpp
  oracle_agent.cpp
  report.cpp
  runner.cpp
  sharding.cpp)
add_library(sonar::eval ALIAS sonar_eval)
target_link_libraries(sonar_eval
  PUBLIC sonar::core sonar::sim sonar::policy
  PRIVATE Threads::Threads sonar_warnings)
