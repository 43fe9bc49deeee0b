# ParseDemoCsv, ReadTrajectoryCsv (trainer). Seeds: tests/data/fuzz/demo_csv.
if(HNDP_RUNTIME_ONLY)
  return()
endif()
hndp_add_fuzz_target(NAME demo_csv SOURCES demo_csv_fuzzer.cpp LIBS hndp::trainer
                     INSTRUMENT hndp_trainer CORPUS tests/data/fuzz/demo_csv LABELS trainer)
