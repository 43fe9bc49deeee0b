# `hndp replay` end to end: recordings made by hndp-run on simulated drives,
# replayed with the same model (pass), a perturbed one (fail with a diff) and
# corrupted recordings (named errors).
if(TARGET hndp-run AND TARGET hndp)
  hndp_add_gtest(NAME replay_test SOURCES replay_test.cpp
    LIBS hndp::deploy hndp_test_command hndp_test_scratch_dir LABELS cli)
  target_compile_definitions(replay_test PRIVATE
    HNDP_EXE="$<TARGET_FILE:hndp>" HNDP_RUN_EXE="$<TARGET_FILE:hndp-run>")
  add_dependencies(replay_test hndp hndp-run)
endif()
