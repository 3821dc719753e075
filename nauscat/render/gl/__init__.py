"""GL services: the context, extensions, queries, state, readback and the window."""
