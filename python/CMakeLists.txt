# The `sonar` Python package (docs/python.md): the pybind11 extension `sonar._core` and the
# pure-Python modules, laid out in build/python/sonar/ so that `PYTHONPATH=build/python python3
# -c "import sonar"` works from the build tree. Debian's python3 (/usr/bin/python3), whose
# headers python3-dev installs; pybind11 from pybind11-dev.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(SONAR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/sonar)
pybind11_add_module(sonar_python MODULE src/module.cpp)
set_target_properties(sonar_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SONAR_PYTHON_DIR})
target_link_libraries(sonar_python PRIVATE sonar_agent_setup sonar::eval sonar::policy sonar_warnings)

# The pure-Python modules and the committed TPM checkpoint (for an installed package, which
# has no source tree), copied whenever they change.
set(SONAR_PYTHON_SOURCES __init__.py bench.py eval.py habitat.py)
set(outputs)
foreach(f ${SONAR_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${SONAR_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/sonar/${f}
            ${SONAR_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sonar/${f})
  list(APPEND outputs ${SONAR_PYTHON_DIR}/${f})
endforeach()
add_custom_command(OUTPUT ${SONAR_PYTHON_DIR}/models/tpm.pt
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/models/tpm/tpm.pt
          ${SONAR_PYTHON_DIR}/models/tpm.pt
  DEPENDS ${PROJECT_SOURCE_DIR}/models/tpm/tpm.pt)
list(APPEND outputs ${SONAR_PYTHON_DIR}/models/tpm.pt)
add_custom_target(sonar_python_files ALL DEPENDS ${outputs})
add_dependencies(sonar_python sonar_python_files)

# `cmake --install build --component python --prefix /usr/local` (docs/python.md): the package
# into /usr/local/lib/python3.X/dist-packages/sonar, which Debian's python3 searches.
set(SONAR_PYTHON_SITE lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
install(DIRECTORY ${SONAR_PYTHON_DIR} DESTINATION ${SONAR_PYTHON_SITE} COMPONENT python
        PATTERN "__pycache__" EXCLUDE)

if(SONAR_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES
    TIMEOUT 1200
    COST 10000  # the longest entry: started first by ctest -j
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;SONAR_BINARY=$<TARGET_FILE:sonar>;SONAR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
