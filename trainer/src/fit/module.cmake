# Ceres local DMP fits (docs/DMP.md, "Fitting").
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dmp_fit.cpp)
