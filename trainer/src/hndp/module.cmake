# trainer/hndp: the H-NDP loop (distillation of local experts into the global NDP).
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/distill.cpp)
