# Model::LoadBytes (runtime). Seeds: tests/data/model/fuzz_corpus (valid and broken models).
hndp_add_fuzz_target(NAME model_load SOURCES model_load_fuzzer.cpp LIBS hndp::runtime
                     INSTRUMENT hndp_runtime CORPUS tests/data/model/fuzz_corpus LABELS runtime)
