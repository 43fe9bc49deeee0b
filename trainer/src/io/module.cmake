# File formats of the DMP layer: demo CSV, DMP parameter JSON, limits JSON, atomic writes,
# provenance timestamps.
target_sources(hndp_trainer PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/demo_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dmp_params_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/goal_bounds_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/json_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/path_inside.cpp
  ${CMAKE_CURRENT_LIST_DIR}/png_pixel_data.cpp)
