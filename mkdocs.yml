site_name: nauscat
site_description: A Nau3D-style XML scene runtime on moderngl, for porting and checking atmospheric scattering shaders
docs_dir: docs
site_dir: site
strict: true
theme:
  name: readthedocs
hooks:
  - docs/hooks/site.py
exclude_docs: |
  hooks/
  make_charts.py
  make_images.sh
nav:
  - Home: index.md
  - Guide: guide.md
  - The scattering scenes: scenes.md
  - Fidelity: fidelity.md
  - The LUT ports: lut-ports.md
  - Comparing ports: compare.md
  - Physics and the reference: physics.md
  - The physical truth: physics-truth.md
  - Bench, budget and stability: studies.md
  - Nau3D's format and projects: corpus.md
  - nauscat's projects in Nau3D: nau3d-export.md
  - Parity with Nau3D itself: parity.md
  - Threat model: threat-model.md
  - Command line: cli.md
  - Python API: api.md
  - Architecture: architecture.md
validation:
  nav:
    omitted_files: info
  links:
    not_found: warn
    anchors: warn
