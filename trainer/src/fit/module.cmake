# Ceres local DMP fits (docs/DMP.md, "Fitting") and the example demo to try them on.
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dmp_fit.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/example_demo.cpp)
