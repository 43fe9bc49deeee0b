# CheckImageFile, ReadImageFile, LoadDigitObservation (trainer, OpenCV). Seeds: tests/data/fuzz/image.
if(HNDP_RUNTIME_ONLY)
  return()
endif()
hndp_add_fuzz_target(NAME image_cv SOURCES image_cv_fuzzer.cpp LIBS hndp::trainer
                     INSTRUMENT hndp_trainer CORPUS tests/data/fuzz/image LABELS trainer)
