# Ceres local DMP fits (DESIGN.md §5).
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dmp_fit.cpp)
