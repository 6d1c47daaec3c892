# The progress reporter lives in the executable's folder (src/cli is linked
# whole into snowfx, not a library): its unit test compiles it in.
target_sources(test_cli PRIVATE ${CMAKE_SOURCE_DIR}/raytracer/src/cli/progress.cpp)
