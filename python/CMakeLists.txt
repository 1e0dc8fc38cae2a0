# The Python module `vsrrt` (docs/PYTHON.md): pybind11 bindings over the stages and the command-line tool's
# shared functions (apps/vsrrt's vsrrt_app_support), its pytest suite (python/test, run by ctest) and the
# .pyi stub. Debian's packages: pybind11-dev, python3-dev, python3-numpy, python3-pytest. Built into
# build/python/vsrrt: `PYTHONPATH=build/python python3 -c "import vsrrt"`.

# Debian's interpreter, whose numpy and pytest come from apt (a virtualenv's or pyenv's python3 first in
# PATH may have neither); -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "vsrrt: the Python module is skipped (pybind11 or Python's headers not found; "
                 "scripts/install-deps.sh installs them)")
  return()
endif()
message(STATUS "vsrrt: building the Python module (python/) for ${Python3_EXECUTABLE}")

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
set(VSRRT_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/vsrrt)
# NO_EXTRAS: no link-time optimization (the bindings only convert; LTO doubled the link time).
pybind11_add_module(vsrrt_python MODULE NO_EXTRAS
  src/module.cc
  src/conversions.cc
  src/perception.cc
  src/robot.cc
  src/planning.cc
  src/servo.cc
  src/simulation.cc)
set_target_properties(vsrrt_python PROPERTIES OUTPUT_NAME _vsrrt LIBRARY_OUTPUT_DIRECTORY ${VSRRT_PYTHON_PACKAGE})
target_link_libraries(vsrrt_python PRIVATE vsrrt_app_support opencv_core opencv_imgproc)
# The package's Python files beside the extension, copied at build time.
set(python_files __init__.py __init__.pyi py.typed)
foreach(file ${python_files})
  add_custom_command(TARGET vsrrt_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/vsrrt/${file} ${VSRRT_PYTHON_PACKAGE}/${file})
endforeach()

# cmake --install build --prefix P puts the package in P/lib/python3/dist-packages/vsrrt (Debian's python3
# reads /usr/lib/python3/dist-packages; elsewhere set PYTHONPATH=P/lib/python3/dist-packages).
set(VSRRT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH "Where cmake --install puts the vsrrt package")
install(TARGETS vsrrt_python LIBRARY DESTINATION ${VSRRT_PYTHON_INSTALL_DIR}/vsrrt)
list(TRANSFORM python_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/vsrrt/)
install(FILES ${python_files} DESTINATION ${VSRRT_PYTHON_INSTALL_DIR}/vsrrt)

# The pytest suite, one ctest per file (so ctest -j runs them side by side), against the build's package
# and the vsrrt program (the tests compare with its outputs).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE python_test_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT python_test_rc EQUAL 0)
  message(STATUS "vsrrt: the Python tests are skipped (${Python3_EXECUTABLE} lacks numpy or pytest)")
  return()
endif()
# In a sanitized build (make sanitize) the module needs the sanitizers' runtimes loaded before Debian's
# unsanitized interpreter ("ASan runtime does not come first"), and LeakSanitizer is off for these tests:
# CPython keeps its own objects until exit by design (the C++ tests keep leak detection on).
set(python_test_env "")
if(VSRRT_SANITIZE)
  set(preload "")
  foreach(sanitizer address undefined)
    if(VSRRT_SANITIZE MATCHES "${sanitizer}")
      set(runtime libasan.so)
      if(sanitizer STREQUAL "undefined")
        set(runtime libubsan.so)
      endif()
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime} OUTPUT_VARIABLE path
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(IS_ABSOLUTE "${path}")
        list(APPEND preload ${path})
      endif()
    endif()
  endforeach()
  list(JOIN preload ":" preload)
  set(python_test_env ";LD_PRELOAD=${preload};ASAN_OPTIONS=detect_leaks=0:strict_string_checks=1")
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.py)
foreach(test ${python_tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VSRRT_PROGRAM=$<TARGET_FILE:vsrrt>;VSRRT_SHARED_DATA_DIR=${VSRRT_SHARED_DATA_DIR}${python_test_env}")
endforeach()
