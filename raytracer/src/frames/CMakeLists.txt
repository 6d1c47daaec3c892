snowfx_area(frames)
