# Runs `nlbtc speech-model` into OUT and fails unless it wrote the shipped files byte for byte.
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
execute_process(COMMAND ${emulator} ${NLBTC} speech-model -o ${OUT} WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "nlbtc speech-model failed (${status})")
endif()
foreach(ext lm dic)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}.${ext} ${SOURCE_DIR}/model/robot.${ext}
                  RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "model/robot.${ext} is not what `nlbtc speech-model` writes now: run it and commit the result")
  endif()
endforeach()
