# The controller binary must not need Ceres or OpenCV: hndp-run's dynamic
# section (NEEDED) and symbol tables must not mention them. A camera plugin,
# when built, is a separate file, and it is the one that needs OpenCV (which
# also shows this check can see an OpenCV dependency).
#   cmake -DREADELF=... -DEXE=hndp-run [-DPLUGIN=libhndp_camera_opencv.so] -P check_needed.cmake
if(NOT READELF OR NOT EXISTS "${READELF}")
  message(FATAL_ERROR "readelf not found ('${READELF}'): install binutils")
endif()

function(needed_of file out)
  execute_process(COMMAND "${READELF}" -dW "${file}" OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "readelf -d ${file} failed (${rc})")
  endif()
  string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*\\[[^]\n]+\\]" lines "${text}")
  set(libs "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE ".*\\[([^]]+)\\].*" "\\1" lib "${line}")
    list(APPEND libs "${lib}")
  endforeach()
  set(${out} "${libs}" PARENT_SCOPE)
endfunction()

needed_of("${EXE}" exe_needed)
message(STATUS "hndp-run NEEDED: ${exe_needed}")
if(NOT exe_needed MATCHES "libc\\.so")
  message(FATAL_ERROR "${EXE}: no libc.so in NEEDED (${exe_needed}): the readelf output was not understood")
endif()
foreach(lib IN LISTS exe_needed)
  if(lib MATCHES "^lib(ceres|opencv_|glog|gflags)|^libhndp_camera")
    message(FATAL_ERROR "${EXE} needs ${lib}: the controller binary must link neither Ceres nor OpenCV")
  endif()
endforeach()

# Statically linked Ceres/OpenCV would not show in NEEDED: look at the symbols too.
execute_process(COMMAND "${READELF}" -sW "${EXE}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -s ${EXE} failed (${rc})")
endif()
string(REGEX MATCH "[^ \n]*_ZN(5ceres|2cv)[^ \n]*" symbol "${symbols}")
if(symbol)
  message(FATAL_ERROR "${EXE} contains the Ceres/OpenCV symbol ${symbol}")
endif()

if(PLUGIN)
  if(NOT EXISTS "${PLUGIN}")
    message(FATAL_ERROR "camera plugin ${PLUGIN} was not built")
  endif()
  needed_of("${PLUGIN}" plugin_needed)
  message(STATUS "camera plugin NEEDED: ${plugin_needed}")
  if(NOT plugin_needed MATCHES "libopencv_videoio")
    message(FATAL_ERROR "${PLUGIN} does not need libopencv_videoio (${plugin_needed})")
  endif()
endif()
