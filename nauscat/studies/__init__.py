"""Studies built on the runtime, the comparison harness and the physics: the reference image of a
project, and (later) speed against accuracy and stability sweeps."""
