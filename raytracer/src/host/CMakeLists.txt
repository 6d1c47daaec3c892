snowfx_area(host DEPS scene cache LIBS ${CMAKE_DL_LIBS})
