# The fingerprint of a tree: the same code in another folder gives the same
# value; editing, adding or removing a trainer, runtime or schema file changes
# it; files elsewhere (docs) do not; an unchanged tree leaves the header
# untouched (nothing recompiles).
file(REMOVE_RECURSE ${WORK_DIR})

function(make_tree dir)
  file(WRITE ${dir}/trainer/src/nn/adam.cpp "// adam\n")
  file(WRITE ${dir}/trainer/include/hndp/trainer/task.h "// task\n")
  file(WRITE ${dir}/runtime/src/kernels/conv.cpp "// conv\n")
  file(WRITE ${dir}/schemas/hndp_model.fbs "table Model {}\n")
  file(WRITE ${dir}/docs/HNDP.md "# docs\n")
endfunction()

# Runs the script on `dir`; sets `var` to the fingerprint it wrote.
function(fingerprint dir var)
  execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${dir} -DOUT=${dir}.h -P ${SCRIPT}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fingerprint test: script failed on ${dir}: ${err}")
  endif()
  file(STRINGS ${dir}.h line REGEX "#define HNDP_TRAINER_SOURCE")
  if(NOT line MATCHES "\"([0-9a-f]+)\"")
    message(FATAL_ERROR "fingerprint test: ${dir}.h has no fingerprint: '${line}'")
  endif()
  string(LENGTH "${CMAKE_MATCH_1}" n)
  if(NOT n EQUAL 16)
    message(FATAL_ERROR "fingerprint test: '${CMAKE_MATCH_1}' is not 16 hex digits")
  endif()
  set(${var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

function(expect what a op b)
  if((op STREQUAL "==" AND NOT a STREQUAL b) OR (op STREQUAL "!=" AND a STREQUAL b))
    message(FATAL_ERROR "fingerprint test: ${what}: ${a} ${op} ${b} does not hold")
  endif()
endfunction()

make_tree(${WORK_DIR}/a)
make_tree(${WORK_DIR}/elsewhere/b)
fingerprint(${WORK_DIR}/a fa)
fingerprint(${WORK_DIR}/elsewhere/b fb)
expect("same code in another folder" ${fa} == ${fb})

file(TIMESTAMP ${WORK_DIR}/a.h before "%s")
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
fingerprint(${WORK_DIR}/a again)
file(TIMESTAMP ${WORK_DIR}/a.h after "%s")
expect("unchanged tree, same value" ${again} == ${fa})
expect("unchanged tree, header not rewritten" ${after} == ${before})

file(WRITE ${WORK_DIR}/elsewhere/b/docs/HNDP.md "# other docs\n")
fingerprint(${WORK_DIR}/elsewhere/b f)
expect("docs are not trainer code" ${f} == ${fa})

file(WRITE ${WORK_DIR}/elsewhere/b/trainer/src/nn/adam.cpp "// adam, beta2 0.998\n")
fingerprint(${WORK_DIR}/elsewhere/b f_edit)
expect("an edited trainer file" ${f_edit} != ${fa})

make_tree(${WORK_DIR}/c)
file(WRITE ${WORK_DIR}/c/runtime/src/kernels/gemm.cpp "// new kernel\n")
fingerprint(${WORK_DIR}/c f_add)
expect("an added runtime file" ${f_add} != ${fa})

make_tree(${WORK_DIR}/d)
file(REMOVE ${WORK_DIR}/d/schemas/hndp_model.fbs)
fingerprint(${WORK_DIR}/d f_rm)
expect("a removed schema" ${f_rm} != ${fa})

make_tree(${WORK_DIR}/e)
file(RENAME ${WORK_DIR}/e/trainer/src/nn/adam.cpp ${WORK_DIR}/e/trainer/src/nn/sgd.cpp)
fingerprint(${WORK_DIR}/e f_mv)
expect("a renamed file" ${f_mv} != ${fa})

# A wrong ROOT is an error, not the fingerprint of nothing.
file(MAKE_DIRECTORY ${WORK_DIR}/empty/docs)
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${WORK_DIR}/empty -DOUT=${WORK_DIR}/empty.h
                        -P ${SCRIPT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "no sources under")
  message(FATAL_ERROR "fingerprint test: an empty tree gave rc ${rc}: ${err}")
endif()

file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "fingerprint test: ok (${fa})")
