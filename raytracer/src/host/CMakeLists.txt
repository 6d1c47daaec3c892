snowfx_area(host DEPS scene LIBS ${CMAKE_DL_LIBS})
