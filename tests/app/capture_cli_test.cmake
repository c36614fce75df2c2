# beamgrasp capture --sim on a mesh file it has never seen (an STL written here), then the
# independent reader; and the documented exit statuses for bad input and bad usage.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
# A tetrahedron-capped prism as ASCII STL.
set(stl "solid wedge\n")
function(facet a b c)
  set(stl "${stl}facet normal 0 0 0\nouter loop\nvertex ${a}\nvertex ${b}\nvertex ${c}\nendloop\nendfacet\n" PARENT_SCOPE)
endfunction()
set(p0 "-15 -10 0") 
set(p1 "15 -10 0")
set(p2 "0 15 0")
set(q0 "-15 -10 20")
set(q1 "15 -10 20")
set(q2 "0 15 20")
facet("${p0}" "${p2}" "${p1}")
facet("${q0}" "${q1}" "${q2}")
facet("${p0}" "${p1}" "${q1}")
facet("${p0}" "${q1}" "${q0}")
facet("${p1}" "${p2}" "${q2}")
facet("${p1}" "${q2}" "${q1}")
facet("${p2}" "${p0}" "${q0}")
facet("${p2}" "${q0}" "${q2}")
set(stl "${stl}endsolid wedge\n")
file(WRITE ${WORK}/wedge.stl "${stl}")

execute_process(COMMAND ${BEAMGRASP} capture --sim --object ${WORK}/wedge.stl --pose random --seed 4
                        --laser-spacing 3 --out ${WORK}/capture RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "capture from a mesh file failed: ${rc}")
endif()
# The independent reader of the spec takes the capture folder `dir` (`what` names it in the failure).
function(check_capture dir what)
  execute_process(COMMAND ${PYTHON} ${SOURCE}/tools/check_capture.py ${dir} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the independent reader rejected ${what}")
  endif()
endfunction()
check_capture(${WORK}/capture "the capture")

execute_process(COMMAND ${BEAMGRASP} capture --sim --object ${WORK}/missing.ply --out ${WORK}/x
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "missing.ply")
  message(FATAL_ERROR "a missing mesh should exit 1 naming the file: ${rc} ${err}")
endif()
if(EXISTS ${WORK}/x)
  message(FATAL_ERROR "a failed capture left output behind")
endif()
execute_process(COMMAND ${BEAMGRASP} capture --sim --pose sideways --out ${WORK}/y RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "bad usage should exit 2: ${rc}")
endif()

# --views auto with the volumetric gain: the choice is recorded in volume (mm^3), the extras are in
# the capture as ordinary views, and the independent reader takes it.
execute_process(COMMAND ${BEAMGRASP} capture --sim --object ${WORK}/wedge.stl --pose tilted --seed 2
                        --laser-spacing 3 --views auto --view-gain volume --out ${WORK}/auto
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "expected to settle [0-9]+ mm\\^3")
  message(FATAL_ERROR "capture --views auto --view-gain volume failed or did not say mm^3: ${rc} ${out}")
endif()
file(READ ${WORK}/auto/truth/next_views.json choice)
string(JSON gain GET "${choice}" gain)
string(JSON unobserved GET "${choice}" unobserved_volume_mm3)
string(JSON taken LENGTH "${choice}" chosen)
if(NOT gain STREQUAL "volume" OR NOT unobserved GREATER 0 OR taken LESS 1)
  message(FATAL_ERROR "next_views.json: gain '${gain}', unobserved ${unobserved} mm^3, ${taken} chosen")
endif()
check_capture(${WORK}/auto "the capture with extra views")

# --pad green: the nine views on a cloth with folds and a shadow. The capture is still the format
# (its views in colour), `model` segments every view by colour and has its round, and says so.
execute_process(COMMAND ${BEAMGRASP} capture --sim --object hexnut --pose tilted --seed 5 --laser-spacing 4 --pad green
                        --out ${WORK}/cloth
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "capture --pad green: rc ${rc}")
endif()
check_capture(${WORK}/cloth "the capture on a cloth")
execute_process(COMMAND ${BEAMGRASP} model ${WORK}/cloth --out ${WORK}/cloth-model --eval
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
file(READ ${WORK}/cloth-model/model.json j)
string(JSON first GET "${j}" segmentation views 0)
string(JSON last GET "${j}" segmentation views 8)
string(JSON rounds LENGTH "${j}" segmentation rounds)
string(JSON iou GET "${j}" eval combined_iou)
if(NOT rc EQUAL 0 OR NOT first STREQUAL "colour" OR NOT last STREQUAL "colour" OR NOT rounds EQUAL 1 OR iou LESS 0.7)
  message(FATAL_ERROR "model on a cloth: rc ${rc}, views ${first} .. ${last}, ${rounds} rounds, IoU ${iou}")
endif()
execute_process(COMMAND ${BEAMGRASP} model ${SOURCE}/datasets/hexnut-flat --out ${WORK}/pad-model
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
file(READ ${WORK}/pad-model/model.json j)
string(JSON first GET "${j}" segmentation views 0)
string(JSON rounds LENGTH "${j}" segmentation rounds)
if(NOT rc EQUAL 0 OR NOT first STREQUAL "pad" OR NOT rounds EQUAL 0)
  message(FATAL_ERROR "model on the black pad: rc ${rc}, view 0 ${first}, ${rounds} rounds")
endif()
