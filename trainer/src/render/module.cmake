target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/scene_canvas.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/panda_drawing.cpp)
