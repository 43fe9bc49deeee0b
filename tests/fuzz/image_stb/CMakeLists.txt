# deploy::LoadImageFile, stb_image (runtime-only build). Seeds: tests/data/fuzz/image.
if(NOT TARGET hndp_deploy)
  return()
endif()
hndp_add_fuzz_target(NAME image_stb SOURCES image_stb_fuzzer.cpp LIBS hndp_deploy
                     INSTRUMENT hndp_deploy CORPUS tests/data/fuzz/image LABELS bridge)
