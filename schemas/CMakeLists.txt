# Generated FlatBuffers headers for the model file (owned by the model module).
# Until hndp_model.fbs exists this folder only provides an empty interface target.
add_library(hndp_schema INTERFACE)
add_library(hndp::schema ALIAS hndp_schema)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/schema.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/schema.cmake)
endif()
