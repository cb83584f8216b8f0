# Imported targets for the OpenCV modules we use, from Debian's per-module -dev packages
# (libopencv-core-dev, ...). Debian ships OpenCVConfig.cmake only in the libopencv-dev
# meta-package, which would pull in every module (VTK, Qt, ...); we need four.
find_path(SONAR_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module IN ITEMS ${SONAR_OPENCV_MODULES})
  find_library(SONAR_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(opencv_${module} SHARED IMPORTED)
  set_target_properties(opencv_${module} PROPERTIES
    IMPORTED_LOCATION ${SONAR_OPENCV_${module}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${SONAR_OPENCV_INCLUDE_DIR})
endforeach()
