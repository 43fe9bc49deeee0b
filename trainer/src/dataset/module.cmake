target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dataset_io.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/dataset_writer.cpp)
