snowfx_area(farm DEPS frames)
