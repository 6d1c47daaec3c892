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
# sqrt and friends need not set errno (nothing reads it): without this every
# std::sqrt carries a test-and-branch to a libm call for negative inputs.
# Values are unchanged (IEEE sqrt is exact either way).
target_compile_options(snowfx_render PRIVATE -fno-math-errno)
# simd8.h's 32-byte vectors, built without AVX (SNOWFX_ARCH=x86-64), make GCC
# warn that they would change a calling convention: they only pass between
# inline functions, never across an interface.
target_compile_options(snowfx_render PRIVATE -Wno-psabi)
