# ParseBusConfig (firmware bridge, runtime-only build). Seeds: tests/data/fuzz/bus_config.
hndp_add_fuzz_target(NAME bus_config SOURCES bus_config_fuzzer.cpp LIBS hndp::firmware_bridge
                     INSTRUMENT hndp_bridge CORPUS tests/data/fuzz/bus_config LABELS bridge)
