# Runs the self-motion tool on the justin right arm and checks it wrote its CSV.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${TOOL} --model ${MODEL_DIR}/justin.yaml --arm right --out ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hrik_selfmotion failed with ${rc}")
endif()
if(NOT EXISTS ${OUT}/selfmotion.csv)
  message(FATAL_ERROR "hrik_selfmotion wrote no selfmotion.csv")
endif()
