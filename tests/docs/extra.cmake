# The documentation that is generated from code stays equal to it:
#   docs.parameters_current  docs/parameters/*.md are exactly what `snowfx
#                            schema ... --markdown` and `snowfx generators
#                            --markdown` print from the parameter tables
#                            (rewrite them: cmake --build build --target docs_parameters).
add_test(NAME docs.parameters_current
         COMMAND ${CMAKE_COMMAND} -DSNOWFX=$<TARGET_FILE:snowfx> -DDOCS_DIR=${CMAKE_SOURCE_DIR}/docs/parameters
                 -DMODE=check -DWORK_DIR=${CMAKE_BINARY_DIR}/test_tmp/docs/parameters
                 -P ${CMAKE_SOURCE_DIR}/cmake/ParameterDocs.cmake)
set_tests_properties(docs.parameters_current PROPERTIES LABELS docs TIMEOUT 120)
