# ReadRecording (runtime-only build). Seeds: tests/data/fuzz/recording.
hndp_add_fuzz_target(NAME recording SOURCES recording_fuzzer.cpp LIBS hndp::recording
                     INSTRUMENT hndp_recording CORPUS tests/data/fuzz/recording LABELS runtime)
