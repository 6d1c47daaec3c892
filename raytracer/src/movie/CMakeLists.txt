snowfx_area(movie DEPS stats color frames)
