"""Execution: the runtime loop, pass sequencing, the PassContext, drawing, materials, readback, captures
and the memory budget; on top of gl/, resources/ and scripting/."""
