snowfx_area(render DEPS scene color media LIBS embree PkgConfig::OIIO)
# Materials and lights register themselves from static objects: link this
# archive whole into every consumer so no registration is dropped.
if(TARGET snowfx_render)
  get_target_property(_render_type snowfx_render TYPE)
  if(_render_type STREQUAL "STATIC_LIBRARY")
    target_link_options(snowfx_render INTERFACE
      "LINKER:--whole-archive" "$<TARGET_FILE:snowfx_render>" "LINKER:--no-whole-archive")
  endif()
endif()
