# trainer/driver: Algorithm 1 (H-NDP rounds), its simulated and robot drivers,
# trunk pretraining, training configs, operator labels, model evaluation.
target_sources(hndp_trainer PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/train_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/labels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/evaluate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_seeds.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_diagnostics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pretrain_cache.cpp
  ${CMAKE_CURRENT_LIST_DIR}/state_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_sources.cpp
  ${CMAKE_CURRENT_LIST_DIR}/training_inputs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/round_executors.cpp
  ${CMAKE_CURRENT_LIST_DIR}/local_experts.cpp
  ${CMAKE_CURRENT_LIST_DIR}/distill_round.cpp
  ${CMAKE_CURRENT_LIST_DIR}/progress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hndp_driver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pretrain.cpp)
# The robot driver reads recordings (deploy/recording, its own library).
target_link_libraries(hndp_trainer PUBLIC hndp::recording)
