hndp_add_gtest(NAME writing_test
  SOURCES digit_strokes_test.cpp handwriting_test.cpp digit_recogniser_test.cpp
          write_task_test.cpp digit_photo_test.cpp mnist_digits_test.cpp
  LIBS hndp::trainer hndp_test_images hndp_test_scratch_dir
  LABELS trainer)
