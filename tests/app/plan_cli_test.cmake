# beamgrasp plan: a grasp on a bundled capture that passes the truth check, grasp.json and grasp.png
# written, and why its pads are not on observed surface; a gripper too small for the nut gives found: false and exit 3; one
# that leaves it no room beside the open fingers still grasps it and says so; a bad gripper file exits 1.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${BEAMGRASP} plan ${SOURCE}/datasets/hexnut-flat --out ${WORK}/ok --eval --render --top 3
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "on truth: PASS")
  message(FATAL_ERROR "plan failed: ${rc} ${out}")
endif()
foreach(f model.ply surface_points.ply model.json grasp.json grasp.png)
  if(NOT EXISTS ${WORK}/ok/${f})
    message(FATAL_ERROR "missing ${f}")
  endif()
endforeach()
file(READ ${WORK}/ok/grasp.json j)
string(JSON found GET "${j}" found)
string(JSON n LENGTH "${j}" waypoints)
if(NOT found OR NOT n EQUAL 3)
  message(FATAL_ERROR "grasp.json: found ${found}, ${n} waypoints")
endif()
# The nut's pads rest on its sides, which only silhouettes bound: grasp.json and the output say why.
string(JSON observed GET "${j}" grasp observation pads_observed)
string(JSON why GET "${j}" grasp observation why_not)
if(observed OR NOT why MATCHES "contact [01] is [0-9]+% laser-observed" OR NOT out MATCHES "pads not both laser-observed: contact")
  message(FATAL_ERROR "grasp.json observation: pads_observed ${observed}, why_not '${why}'; output ${out}")
endif()

file(WRITE ${WORK}/small.json "{\"max_opening\": 20}")
execute_process(COMMAND ${BEAMGRASP} plan ${SOURCE}/datasets/hexnut-flat --out ${WORK}/small --gripper ${WORK}/small.json
                RESULT_VARIABLE rc OUTPUT_QUIET)
file(READ ${WORK}/small/grasp.json j)
string(JSON found GET "${j}" found)
string(JSON reason GET "${j}" reason)
string(JSON wide GET "${j}" candidates rejected "wider than the gripper opening")
if(NOT rc EQUAL 3 OR found OR reason STREQUAL "" OR wide LESS 1)
  message(FATAL_ERROR "a 20 mm gripper on the 30 mm nut: rc ${rc}, found ${found}, reason ${reason}, wide ${wide}")
endif()

# A 33 mm opening leaves the 30 mm nut under 2 mm each side: still grasped, and every grasp says so.
file(WRITE ${WORK}/snug.json "{\"max_opening\": 33}")
execute_process(COMMAND ${BEAMGRASP} plan ${SOURCE}/datasets/hexnut-flat --out ${WORK}/snug --gripper ${WORK}/snug.json --top 2
                RESULT_VARIABLE rc OUTPUT_QUIET)
file(READ ${WORK}/snug/grasp.json j)
string(JSON found GET "${j}" found)
string(JSON accepted GET "${j}" candidates accepted)
string(JSON tight GET "${j}" candidates tight)
file(READ ${WORK}/ok/grasp.json j)
string(JSON roomy GET "${j}" candidates tight)
if(NOT rc EQUAL 0 OR NOT found OR NOT tight EQUAL accepted OR NOT roomy EQUAL 0)
  message(FATAL_ERROR "a 33 mm gripper on the 30 mm nut: rc ${rc}, found ${found}, ${tight} of ${accepted} tight; 60 mm: ${roomy} tight")
endif()

file(WRITE ${WORK}/bad.json "{\"jaw_width\": -3}")
execute_process(COMMAND ${BEAMGRASP} plan ${SOURCE}/datasets/hexnut-flat --out ${WORK}/bad --gripper ${WORK}/bad.json
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 1 OR NOT err MATCHES "jaw_width")
  message(FATAL_ERROR "a bad gripper file should exit 1 naming the key: ${rc} ${err}")
endif()

# --table-error: the capture format states no table error; given, every finger keeps 1 mm plus it
# above the table, so the flat bracket's low grasp (its tip at the margin) rises with it.
foreach(e 0 6)
  execute_process(COMMAND ${BEAMGRASP} plan ${SOURCE}/datasets/bracket-flat --out ${WORK}/table${e} --table-error ${e}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "plan --table-error ${e}: rc ${rc}")
  endif()
  file(READ ${WORK}/table${e}/grasp.json j)
  string(JSON z${e} GET "${j}" grasp world_from_tool 11)
endforeach()
if(NOT z6 GREATER z0)
  message(FATAL_ERROR "a 6 mm table error should raise the grasp: tip z ${z0} with none, ${z6} with 6 mm")
endif()
execute_process(COMMAND ${BEAMGRASP} plan ${SOURCE}/datasets/bracket-flat --out ${WORK}/tableneg --table-error -1
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "table-error")
  message(FATAL_ERROR "a negative --table-error should exit 2 naming the option: ${rc} ${err}")
endif()
