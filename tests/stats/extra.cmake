# Image tests through the user-facing CMake helper (cmake/SnowfxImageTest.cmake),
# exactly as a studio's project would write them (docs/image-tests.md).
include(${CMAKE_SOURCE_DIR}/cmake/SnowfxImageTest.cmake)

# Analytic: a convex albedo-0.5 sphere under a uniform sky of radiance 1 is
# exactly 0.5 wherever it covers the pixel (the centre region).
snowfx_add_image_test(
  NAME image.furnace_sphere
  SCENE ${CMAKE_SOURCE_DIR}/tests/data/furnace_sphere.json
  SPP 16
  REGION 12,12,20,20
  EXPECT "mean(R)=0.5±4se" "mean(G)=0.5±4se" "mean(B)=0.5±4se" "nan(R)=0" "inf(R)=0"
  LABELS image stats)

# Against a reference: 16 spp against 256 spp (rendered once into the build tree).
snowfx_add_image_test(
  NAME image.turntable_reference
  SCENE ${CMAKE_SOURCE_DIR}/tests/data/farm_turntable.json
  SPP 16
  SEED 3
  FRAME 1
  REFERENCE ${CMAKE_CURRENT_BINARY_DIR}/snowfx-image-tests/turntable_reference_256spp.exr
  REFERENCE_SPP 256
  LABELS image stats)

# The command-line contract of stats/compare: exit codes CI relies on.
add_test(NAME stats.cli_exit_codes
         COMMAND ${CMAKE_SOURCE_DIR}/tests/stats/cli_exit_codes.sh $<TARGET_FILE:snowfx>
                 ${CMAKE_SOURCE_DIR}/tests/data/furnace_sphere.json ${CMAKE_BINARY_DIR}/test_tmp/stats)
set_tests_properties(stats.cli_exit_codes PROPERTIES LABELS stats TIMEOUT 300)
