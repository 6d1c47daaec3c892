# The parameter reference pages docs/parameters/*.md, generated from the
# tables that validate scene files (`snowfx schema`, `snowfx generators`).
# Script mode:
#   cmake -DSNOWFX=bin/snowfx -DDOCS_DIR=docs/parameters -DMODE=write -P ParameterDocs.cmake
#     rewrites the pages (target docs_parameters);
#   cmake -DSNOWFX=... -DDOCS_DIR=... -DMODE=check -DWORK_DIR=tmp -P ParameterDocs.cmake
#     fails, naming the page and showing the difference, when a committed page
#     is not what the tables produce, is missing, or is not generated at all
#     (test docs.parameters_current).
cmake_minimum_required(VERSION 3.22)
foreach(v SNOWFX DOCS_DIR MODE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "ParameterDocs.cmake: -D${v}=... is required")
  endif()
endforeach()

# page -> the snowfx arguments that print it
set(pages materials lights objects generators)
set(args_materials schema materials --markdown)
set(args_lights schema lights --markdown)
set(args_objects schema objects --markdown)
set(args_generators generators --markdown)

if(MODE STREQUAL "write")
  set(out_dir ${DOCS_DIR})
elseif(MODE STREQUAL "check")
  if(NOT DEFINED WORK_DIR)
    message(FATAL_ERROR "ParameterDocs.cmake: MODE=check needs -DWORK_DIR=...")
  endif()
  set(out_dir ${WORK_DIR})
else()
  message(FATAL_ERROR "ParameterDocs.cmake: MODE must be write or check, got '${MODE}'")
endif()
file(MAKE_DIRECTORY ${out_dir})

set(stale "")
foreach(page ${pages})
  set(file ${out_dir}/${page}.md)
  list(JOIN args_${page} " " command)
  execute_process(COMMAND ${SNOWFX} ${args_${page}} OUTPUT_FILE ${file}.tmp RESULT_VARIABLE rc
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    file(REMOVE ${file}.tmp)
    message(FATAL_ERROR "snowfx ${command} failed (exit ${rc}): ${err}")
  endif()
  file(RENAME ${file}.tmp ${file})
  if(MODE STREQUAL "check")
    set(committed ${DOCS_DIR}/${page}.md)
    if(NOT EXISTS ${committed})
      list(APPEND stale "${committed} is missing")
      continue()
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${committed} ${file} RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      list(APPEND stale "${committed} differs from `snowfx ${command}`")
      find_program(DIFF diff)
      if(DIFF)
        execute_process(COMMAND ${DIFF} -u ${committed} ${file})
      endif()
    endif()
  endif()
endforeach()

if(MODE STREQUAL "check")
  file(GLOB committed_pages ${DOCS_DIR}/*.md)
  foreach(f ${committed_pages})
    get_filename_component(name ${f} NAME_WE)
    if(NOT name IN_LIST pages)
      list(APPEND stale "${f} is not generated from any table (remove it or add it to cmake/ParameterDocs.cmake)")
    endif()
  endforeach()
  if(stale)
    list(JOIN stale "\n  " lines)
    message(FATAL_ERROR "parameter pages out of date:\n  ${lines}\n"
                        "Rewrite them with: cmake --build <build> --target docs_parameters")
  endif()
  message(STATUS "docs/parameters: all pages equal what the tables produce")
endif()
