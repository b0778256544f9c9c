# sdk.engine_minimal (tests/cmake/engine_minimal.cmake): install, build the C sample against the package,
# bake one frame with it and with `oris bake`, compare. -D ORIS COMPARE BUILD_DIR SOURCE_DIR WORK_DIR C_COMPILER.
set(kFirstFrame 20)
set(kFrames 3)
set(kBakedFrame 21)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

# The package, as an engine team gets it.
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/oris/oris.h include/oris/runtime/player.h include/oris/loader/load_clip.h
          lib/cmake/oris/orisConfig.cmake lib/cmake/oris/orisConfigVersion.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install: ${prefix}/${f} missing")
  endif()
endforeach()

# The sample, a standalone C project.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/samples/engine_minimal -B ${WORK_DIR}/sample -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/sample)

# A clip: procedural rig, scripted capture, solve.
set(d ${WORK_DIR}/shot)
file(MAKE_DIRECTORY ${d})
run(${ORIS} rig procedural --out ${d}/procedural.glb)
run(${ORIS} rig annotate ${d}/procedural.glb --preset procedural --out ${d}/procedural.rig.json)
run(${ORIS} synth script --frames ${kFrames} --first-frame ${kFirstFrame} --out ${d}/script.csv)
run(${ORIS} synth --rig ${d}/procedural.rig.json --weights ${d}/script.csv --out ${d}/capture --threads 2
    --fps 30 --quiet)
run(${ORIS} solve --rig ${d}/procedural.rig.json --capture ${d}/capture/capture.json --out ${d}/clip.glb
    --threads 2 --quiet)
run(${ORIS} bake ${d}/clip.glb --node actor --pc2 ${d}/baked.pc2)

run(${WORK_DIR}/sample/engine_minimal ${d}/clip.glb ${kBakedFrame} ${d}/frame.obj)
message(STATUS "engine_minimal:\n${last_output}")
foreach(expected "node 0 actor: " "clip: 30.000 fps, frames ${kFirstFrame}..")
  string(FIND "${last_output}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "engine_minimal's output lacks \"${expected}\"")
  endif()
endforeach()
run(${COMPARE} ${d}/frame.obj ${d}/baked.pc2 ${kBakedFrame} 1e-6)
message(STATUS "${last_output}")
file(REMOVE_RECURSE ${WORK_DIR})
