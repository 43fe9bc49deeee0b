# trainer/export: trained network -> .hndp (through runtime/model_builder).
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/model_export.cpp)
