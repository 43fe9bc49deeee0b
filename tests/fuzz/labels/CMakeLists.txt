# ParseLabelsCsv (trainer). Seeds: tests/data/fuzz/labels.
if(HNDP_RUNTIME_ONLY)
  return()
endif()
hndp_add_fuzz_target(NAME labels SOURCES labels_fuzzer.cpp LIBS hndp::trainer
                     INSTRUMENT hndp_trainer CORPUS tests/data/fuzz/labels LABELS trainer)
