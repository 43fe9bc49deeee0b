# trainer.source_fingerprint: cmake/HndpSourceFingerprint.cmake on small trees
# (what Table I cells and `hndp --version` report as the trainer's code).
add_test(NAME trainer.source_fingerprint
         COMMAND ${CMAKE_COMMAND}
                 -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/HndpSourceFingerprint.cmake
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fingerprint_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fingerprint_test.cmake)
set_tests_properties(trainer.source_fingerprint PROPERTIES LABELS trainer TIMEOUT 60)
