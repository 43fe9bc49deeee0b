# The dependency arrows of docs/ARCHITECTURE.md, checked at configure time:
#   tools -> trainer -> deploy -> firmware_bridge -> runtime -> io
# A library that links a layer above it, or a runtime that sees a JSON
# library, stops the configure with the offending link named.
include_guard(GLOBAL)

function(hndp_check_no_link target)
  if(NOT TARGET ${target})
    return()
  endif()
  foreach(_prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES INCLUDE_DIRECTORIES
                INTERFACE_INCLUDE_DIRECTORIES)
    get_target_property(_value ${target} ${_prop})
    if(NOT _value)
      continue()
    endif()
    foreach(_item IN LISTS _value)
      foreach(_banned IN LISTS ARGN)
        if("${_item}" MATCHES "${_banned}")
          message(FATAL_ERROR "${target} ${_prop} has '${_item}': against the dependency "
                              "direction of docs/ARCHITECTURE.md (no '${_banned}' here)")
        endif()
      endforeach()
    endforeach()
  endforeach()
endfunction()

set(_above_runtime "nlohmann" "hndp_bridge" "firmware_bridge" "hndp_deploy" "hndp::deploy"
    "hndp_recording" "hndp::recording" "hndp_trainer" "hndp::trainer" "Ceres" "opencv")
hndp_check_no_link(hndp_io "hndp_runtime" "hndp::runtime" ${_above_runtime})
hndp_check_no_link(hndp_runtime ${_above_runtime})
hndp_check_no_link(hndp_bridge "hndp_deploy" "hndp::deploy" "hndp_recording" "hndp::recording"
                   "hndp_trainer" "hndp::trainer" "Ceres" "opencv")
hndp_check_no_link(hndp_recording "hndp_trainer" "hndp::trainer" "Ceres" "opencv")
hndp_check_no_link(hndp_deploy "hndp_trainer" "hndp::trainer" "Ceres" "opencv")
unset(_above_runtime)
