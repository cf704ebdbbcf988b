# `rig sim contact --pair PAIR` must print exactly the stored curve (data/contact_PAIR.csv):
# the command and the simulation call the same normal law, and it does not change.
execute_process(COMMAND ${RIG} sim contact --pair ${PAIR} --cycles 2 OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rig sim contact --pair ${PAIR} failed (${rc})")
endif()
file(READ ${GOLDEN} want)
if(NOT out STREQUAL want)
  file(WRITE ${GOLDEN}.now "${out}")
  message(FATAL_ERROR "rig sim contact --pair ${PAIR} differs from ${GOLDEN} (output in ${GOLDEN}.now)")
endif()
