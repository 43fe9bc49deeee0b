# ReadTrainConfig (trainer). Seeds: tests/data/fuzz/config.
if(HNDP_RUNTIME_ONLY)
  return()
endif()
hndp_add_fuzz_target(NAME config SOURCES config_fuzzer.cpp LIBS hndp::trainer
                     INSTRUMENT hndp_trainer CORPUS tests/data/fuzz/config LABELS trainer)
