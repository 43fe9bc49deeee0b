# deploy/: the layer between the programs (tools/) and the controller
# libraries (firmware_bridge/, runtime/). io/ is its floor: plain C++ and
# POSIX, usable by every layer (docs/ARCHITECTURE.md).
add_subdirectory(io)
