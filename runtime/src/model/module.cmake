# Model file: loading + verification (model.cpp; state-input models in
# state_input.cpp), status codes, the builder used by the trainer's exporter
# and `hndp model init` (model_builder.cpp).
target_sources(hndp_runtime PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/status.cpp
  ${CMAKE_CURRENT_LIST_DIR}/model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/state_input.cpp
  ${CMAKE_CURRENT_LIST_DIR}/model_builder.cpp)
target_link_libraries(hndp_runtime PUBLIC hndp_schema)
