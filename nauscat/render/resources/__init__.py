"""GPU resources: textures, buffers, uniform blocks, uniforms (valueof -> bytes), shaders and their
preprocessing; on top of gl/."""
