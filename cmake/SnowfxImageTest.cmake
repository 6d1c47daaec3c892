# SnowfxImageTest.cmake: statistical image tests of snowfx renders in CTest.
#
#   include(SnowfxImageTest)        # after enable_testing()
#   snowfx_add_image_test(
#     NAME <name>                   # test names: <name>.render, <name>.check
#     SCENE <scene.json>
#     SPP <n>                       # samples per pixel of the test render
#     [SEED <s>]                    # default 1
#     [FRAME <f>]                   # default: the scene's first frame
#     [REFERENCE <ref.exr>          # compare against a reference (snowfx compare)
#       [REFERENCE_SPP <n>]         #   render the reference first if it does not exist
#       [ALPHA <a>] [GRID <n>]]     #   compare options (default 0.01, 4)
#     [EXPECT "<expr>" ...]         # and/or assertions (snowfx stats --expect),
#                                   #   e.g. "mean(R)=0.80±4se" "nan(R)=0"
#     [REGION x0,y0,x1,y1]          # restrict the statistics / comparison
#     [MASK AOV[=ID]]               #   e.g. object_id.id=2
#     [ARGS <render args>...]       # extra `snowfx render` arguments (-D ...)
#     [LABELS <labels>...]          # CTest labels (default: image)
#     [TIMEOUT <seconds>])          # per test (default 300)
#
# The render writes ${CMAKE_CURRENT_BINARY_DIR}/snowfx-image-tests/<name>.exr
# (a CTest fixture, so the check runs after it). A failing comparison writes
# <name>.heatmap.png beside it. The snowfx executable is the `snowfx` target
# when building snowfx itself, else SNOWFX_EXECUTABLE (found on PATH).
# Exit codes follow snowfx: 0 pass, 1 statistical failure, other = error.
# See docs/image-tests.md.

if(TARGET snowfx)
  set(_snowfx_image_test_exe $<TARGET_FILE:snowfx>)
else()
  find_program(SNOWFX_EXECUTABLE snowfx REQUIRED DOC "the snowfx renderer")
  set(_snowfx_image_test_exe ${SNOWFX_EXECUTABLE})
endif()

# Each argument as a CMake bracket argument (blanks and semicolons survive).
function(_snowfx_image_test_quote out)
  set(q "")
  foreach(a ${ARGN})
    string(APPEND q " [=[${a}]=]")
  endforeach()
  set(${out} "${q}" PARENT_SCOPE)
endfunction()

function(snowfx_add_image_test)
  cmake_parse_arguments(T "" "NAME;SCENE;SPP;SEED;FRAME;REFERENCE;REFERENCE_SPP;ALPHA;GRID;REGION;MASK;TIMEOUT"
                        "EXPECT;ARGS;LABELS" ${ARGN})
  foreach(req NAME SCENE SPP)
    if(NOT T_${req})
      message(FATAL_ERROR "snowfx_add_image_test: ${req} is required")
    endif()
  endforeach()
  if(NOT T_REFERENCE AND NOT T_EXPECT)
    message(FATAL_ERROR "snowfx_add_image_test(${T_NAME}): give REFERENCE or EXPECT (or both)")
  endif()
  if(T_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "snowfx_add_image_test(${T_NAME}): unknown arguments ${T_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT T_SEED)
    set(T_SEED 1)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS image)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  get_filename_component(scene ${T_SCENE} ABSOLUTE)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/snowfx-image-tests)
  file(MAKE_DIRECTORY ${dir})
  set(out ${dir}/${T_NAME}.exr)
  set(frame_args)
  if(DEFINED T_FRAME)
    set(frame_args --frames ${T_FRAME})
  endif()
  set(select_args)
  if(T_REGION)
    list(APPEND select_args --region ${T_REGION})
  endif()
  if(T_MASK)
    list(APPEND select_args --mask ${T_MASK})
  endif()

  # 1. the test render, through a generated script: it removes a stale
  # image first (so an old image never passes) and renders the reference
  # when REFERENCE_SPP is given and the reference does not exist yet.
  # Rendered into a folder of its own with a '#' pattern (the frame number
  # is always in the name then), and the one EXR moved to <name>.exr.
  set(work ${dir}/${T_NAME}.frames)
  set(render_cmd ${_snowfx_image_test_exe} render ${scene} --spp ${T_SPP} --seed ${T_SEED} ${frame_args}
                 --progress none -o "${work}/image_####.exr" ${T_ARGS})
  set(body "file(REMOVE [=[${out}]=])\nfile(REMOVE_RECURSE [=[${work}]=])\n")
  if(T_REFERENCE AND T_REFERENCE_SPP)
    get_filename_component(ref ${T_REFERENCE} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_BINARY_DIR})
    math(EXPR ref_seed "${T_SEED} + 1000")
    set(ref_cmd ${_snowfx_image_test_exe} render ${scene} --spp ${T_REFERENCE_SPP} --seed ${ref_seed} ${frame_args}
                --progress none -o "${work}.ref/image_####.exr" ${T_ARGS})
    _snowfx_image_test_quote(q ${ref_cmd})
    string(APPEND body "if(NOT EXISTS [=[${ref}]=])\n  file(REMOVE_RECURSE [=[${work}.ref]=])\n"
           "  execute_process(COMMAND ${q} RESULT_VARIABLE rc)\n"
           "  if(NOT rc EQUAL 0)\n    message(FATAL_ERROR \"rendering the reference failed (exit \${rc})\")\n"
           "  endif()\n  file(GLOB exrs [=[${work}.ref/*.exr]=])\n"
           "  get_filename_component(ref_dir [=[${ref}]=] DIRECTORY)\n  file(MAKE_DIRECTORY \${ref_dir})\n"
           "  file(RENAME \${exrs} [=[${ref}]=])\nendif()\n")
  endif()
  _snowfx_image_test_quote(q ${render_cmd})
  string(APPEND body "execute_process(COMMAND ${q} RESULT_VARIABLE rc)\n"
         "if(NOT rc EQUAL 0)\n  message(FATAL_ERROR \"snowfx render failed (exit \${rc})\")\nendif()\n"
         "file(GLOB exrs [=[${work}/*.exr]=])\nlist(LENGTH exrs n)\n"
         "if(NOT n EQUAL 1)\n  message(FATAL_ERROR \"expected one rendered frame, got \${n}: give FRAME\")\nendif()\n"
         "file(RENAME \${exrs} [=[${out}]=])\n")
  set(script ${dir}/${T_NAME}.render.cmake)
  file(GENERATE OUTPUT ${script} CONTENT "${body}")
  add_test(NAME ${T_NAME}.render COMMAND ${CMAKE_COMMAND} -P ${script})
  set_tests_properties(${T_NAME}.render PROPERTIES FIXTURES_SETUP ${T_NAME}.image LABELS "${T_LABELS}"
                       TIMEOUT ${T_TIMEOUT})

  # 2. the checks
  set(check_cmds)
  if(T_REFERENCE)
    get_filename_component(ref ${T_REFERENCE} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_BINARY_DIR})
    set(cmp ${_snowfx_image_test_exe} compare ${out} ${ref} ${select_args} --heatmap ${dir}/${T_NAME}.heatmap.png)
    if(T_ALPHA)
      list(APPEND cmp --alpha ${T_ALPHA})
    endif()
    if(DEFINED T_GRID)
      list(APPEND cmp --grid ${T_GRID})
    endif()
    add_test(NAME ${T_NAME}.compare COMMAND ${cmp})
    set_tests_properties(${T_NAME}.compare PROPERTIES FIXTURES_REQUIRED ${T_NAME}.image LABELS "${T_LABELS}"
                         TIMEOUT ${T_TIMEOUT})
  endif()
  if(T_EXPECT)
    set(exp)
    foreach(e ${T_EXPECT})
      list(APPEND exp --expect ${e})
    endforeach()
    add_test(NAME ${T_NAME}.expect COMMAND ${_snowfx_image_test_exe} stats ${out} ${select_args} ${exp})
    set_tests_properties(${T_NAME}.expect PROPERTIES FIXTURES_REQUIRED ${T_NAME}.image LABELS "${T_LABELS}"
                         TIMEOUT ${T_TIMEOUT})
  endif()
endfunction()
