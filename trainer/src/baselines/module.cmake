# trainer/baselines: the paper's Table I methods and their benchmark runner.
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/table1.cpp)
