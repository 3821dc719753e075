"""nauscat's projects as Nau3D projects: what in a project Nau3D itself does not read (`constructs`,
behind `nauscat validate --nau3d`) and a plain Nau3D project written from it (`export`, behind
`nauscat export --nau3d`). No OpenGL here: both work on the loaded project and its files."""
