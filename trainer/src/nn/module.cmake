# trainer/nn: layers with forward + backward, losses, Adam, the network.
file(GLOB _hndp_nn_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_trainer PRIVATE ${_hndp_nn_sources})
