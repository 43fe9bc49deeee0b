# LoadDataset + Dataset::LoadImage (trainer). Seeds: tests/data/fuzz/dataset.
if(HNDP_RUNTIME_ONLY)
  return()
endif()
hndp_add_fuzz_target(NAME dataset SOURCES dataset_fuzzer.cpp LIBS hndp::trainer
                     INSTRUMENT hndp_trainer CORPUS tests/data/fuzz/dataset LABELS trainer)
