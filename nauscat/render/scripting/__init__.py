"""Scripting: Lua and Python scripts over one API, and animation; on top of gl/ and resources/."""
