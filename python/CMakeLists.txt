# The Python binding (python/snowfx) needs no build. The Blender add-on is
# packaged as an installable zip: the add-on, the binding vendored inside it
# and the plugin's libraries (python/make_addon_zip.py), rebuilt when any of them
# changes. Target: blender_addon -> build/blender/snowfx_blender.zip.
#
# Python: Debian's /usr/bin/python3 first (scripts/install-deps.sh installs it
# with python3-numpy), else any python3 on PATH.
find_program(SNOWFX_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SNOWFX_PYTHON3)
  find_program(SNOWFX_PYTHON3 NAMES python3 REQUIRED)
endif()
file(GLOB SNOWFX_ADDON_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/snowfx/*.py ${CMAKE_CURRENT_SOURCE_DIR}/snowfx_blender/*.py)
set(SNOWFX_ADDON_ZIP ${CMAKE_BINARY_DIR}/blender/snowfx_blender.zip)
add_custom_command(
  OUTPUT ${SNOWFX_ADDON_ZIP}
  COMMAND ${SNOWFX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_addon_zip.py
          --plugin $<TARGET_FILE:snowfx_snow> --library $<TARGET_FILE:snowfx_snow_vdb> --out ${SNOWFX_ADDON_ZIP}
  DEPENDS ${SNOWFX_ADDON_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/make_addon_zip.py snowfx_snow snowfx_snow_vdb
  COMMENT "Packaging the Blender add-on ${SNOWFX_ADDON_ZIP}"
  VERBATIM)
add_custom_target(blender_addon ALL DEPENDS ${SNOWFX_ADDON_ZIP})
