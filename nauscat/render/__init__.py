"""Rendering on moderngl, in layers, each importing only those below it: gl/ (context, extensions,
state, window), resources/ (GL objects and what feeds them), scripting/ (Lua, Python, animation),
execution/ (the runtime, the PassContext, drawing, readback). tests/test_structure.py checks the order."""
