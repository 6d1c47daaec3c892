snowfx_plugin_area(abi DEPS core)

# The module links every area with WHOLE_ARCHIVE while the areas also link
# each other normally (DEPS): CMake refuses one item with two link features,
# and whole-archiving a library twice gives duplicate symbols. So the module's
# link list is rewritten once: every area inside one --whole-archive group
# (each exactly once), their transitive dependencies after it as usual.
# This belongs in plugin/CMakeLists.txt (the lead's file); it is scheduled
# from here, to run after the module is declared.
function(snowfx_plugin_whole_archive_link)
  get_property(areas GLOBAL PROPERTY SNOWFX_PLUGIN_AREAS)
  set(items "")
  foreach(a ${areas})
    list(APPEND items snowfx_plugin_${a})
  endforeach()
  if(TARGET snowfx_snow AND items)
    set_property(TARGET snowfx_snow PROPERTY LINK_LIBRARIES "")
    target_link_libraries(snowfx_snow PRIVATE "-Wl,--whole-archive" ${items} "-Wl,--no-whole-archive")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR}/plugin CALL snowfx_plugin_whole_archive_link)
