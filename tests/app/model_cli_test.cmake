# beamgrasp model on a bundled capture writes its three files; bad input exits 1 naming the file.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${BEAMGRASP} model ${SOURCE}/datasets/bracket-flat --out ${WORK}/out --eval
                        --debug ${WORK}/pictures
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "model failed: ${rc}")
endif()
foreach(f model.ply surface_points.ply model.json)
  if(NOT EXISTS ${WORK}/out/${f})
    message(FATAL_ERROR "missing ${f}")
  endif()
endforeach()
file(READ ${WORK}/out/model.json j)
string(JSON missed GET "${j}" eval missed_fraction)
string(JSON beams GET "${j}" beams)
if(NOT missed EQUAL 0 OR NOT beams EQUAL 7200)
  message(FATAL_ERROR "model.json: missed ${missed}, beams ${beams}")
endif()
# What the surface rests on: the laser saw part of it, silhouettes bound part of it; and the
# pictures of it, one per view.
string(JSON laser GET "${j}" evidence laser)
string(JSON silhouette GET "${j}" evidence silhouette)
if(NOT laser GREATER 0.1 OR NOT silhouette GREATER 0.1)
  message(FATAL_ERROR "model.json evidence: laser ${laser}, silhouette ${silhouette}")
endif()
# The unobserved volume: part of the model's volume, not none of it, not all of it.
string(JSON unseen GET "${j}" evidence unobserved_share)
if(NOT unseen GREATER 0.05 OR NOT unseen LESS 0.95)
  message(FATAL_ERROR "model.json evidence: unobserved_share ${unseen}")
endif()
foreach(f views/00.png evidence/00.png evidence/08.png pictures.txt)
  if(NOT EXISTS ${WORK}/pictures/${f})
    message(FATAL_ERROR "model --debug: missing ${f}")
  endif()
endforeach()
# --surface silhouettes: the same beams, the mesh's vertices between beam rows on the silhouettes
# (a different surface: the rims no longer bevelled add area).
execute_process(COMMAND ${BEAMGRASP} model ${SOURCE}/datasets/bracket-flat --out ${WORK}/on-silhouettes
                        --surface silhouettes
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "model --surface silhouettes failed: ${rc}")
endif()
file(READ ${WORK}/on-silhouettes/model.json js)
string(JSON beams_s GET "${js}" beams)
string(JSON area GET "${j}" evidence area_mm2)
string(JSON area_s GET "${js}" evidence area_mm2)
if(NOT beams_s EQUAL beams OR NOT area_s GREATER area)
  message(FATAL_ERROR "model --surface silhouettes: beams ${beams_s} (${beams}), area ${area_s} (${area})")
endif()
# A capture whose view image does not decode.
file(COPY ${SOURCE}/datasets/hexnut-flat/ DESTINATION ${WORK}/broken)
file(WRITE ${WORK}/broken/views/04.png "garbage")
execute_process(COMMAND ${BEAMGRASP} model ${WORK}/broken --out ${WORK}/broken-out RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "views/04.png")
  message(FATAL_ERROR "an undecodable view should exit 1 naming it: ${rc} ${err}")
endif()
if(EXISTS ${WORK}/broken-out/model.ply)
  message(FATAL_ERROR "a failed model left output behind")
endif()
# A laser frame that does not decode: the frames are decoded one at a time while modelling, and the
# error still names the file and leaves nothing behind.
file(COPY ${SOURCE}/datasets/hexnut-flat/ DESTINATION ${WORK}/broken-laser)
file(WRITE ${WORK}/broken-laser/laser/010.png "garbage")
execute_process(COMMAND ${BEAMGRASP} plan ${WORK}/broken-laser --out ${WORK}/broken-laser-out RESULT_VARIABLE rc
                ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 1 OR NOT err MATCHES "laser/010.png")
  message(FATAL_ERROR "an undecodable laser frame should exit 1 naming it: ${rc} ${err}")
endif()
if(EXISTS ${WORK}/broken-laser-out/grasp.json)
  message(FATAL_ERROR "a failed plan left output behind")
endif()
