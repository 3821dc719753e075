"""Execution: the runtime loop, pass sequencing, drawing, materials, uniforms, transforms, captures and the memory budget."""
