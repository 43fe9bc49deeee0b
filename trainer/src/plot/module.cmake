# Line-plot figures (OpenCV drawing) for fit/eval/inference reports.
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/plot.cpp)
