"""GPU resources: textures, buffers, uniform blocks, shaders and their preprocessing."""
