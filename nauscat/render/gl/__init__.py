"""GL services: the context, extensions, queries, state and the window (the lowest layer of render/)."""
