snowfx_area(media DEPS scene)
