"""Scripting: Lua and Python scripts over one API, and animation."""
