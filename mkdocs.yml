# The documentation site: `mkdocs build --strict` (a test builds it and executes the notebooks).
site_name: antibacklash
site_description: Redundantly actuated planar parallel robots, path control and the antibacklash task
docs_dir: docs
exclude_docs: |
  hooks.py
  griffe_roles.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - User guide:
      - The paper's experiment: guide/experiment.md
      - Torque distribution: allocation_example.md
      - Any n-RRR robot, sign patterns: guide/any_nrrr.md
      - The backlash study: guide/backlash.md
      - Gears that stay engaged, motor-side sensing: guide/continuity.md
      - Backlash-free motion within the limits: guide/planning.md
      - Sweeps, reports, animations: guide/studies.md
      - Sweeps on several machines: sweeps.md
      - Results in Python: guide/results.md
      - Scenario files and the robot: guide/scenarios.md
      - Any parallel robot from a URDF: guide/robots.md
      - Spatial robots, Delta and Stewart platform: guide/spatial.md
      - When things go wrong: guide/errors.md
      - The code, tests, speed: guide/development.md
  - Notebooks:
      - Torque distribution, a walk-through: notebooks/torque_distribution.ipynb
      - A study with a sweep: notebooks/sweep_study.ipynb
  - Design: design.md
  - API reference:
      - antibacklash: api/index.md
      - robot: api/robot.md
      - trajectory: api/trajectory.md
      - allocation: api/allocation.md
      - control: api/control.md
      - plants: api/plants.md
      - timing: api/timing.md
      - simulation: api/simulation.md
      - scenario: api/scenario.md
      - studies: api/studies.md
      - reporting: api/reporting.md
      - cli: api/cli.md
# A guide page may take a section from README.md (docs/hooks.py: a `<!-- readme: TITLE -->` line).
hooks:
  - docs/hooks.py
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            # Sphinx roles, literal blocks and doctests of the docstrings, as mkdocstrings renders them
            extensions: [docs/griffe_roles.py]
            show_source: false
            show_root_heading: true
            members_order: source
            show_if_no_docstring: false
            filters: ["!^_"]
  - mkdocs-jupyter:
      execute: true
      allow_errors: false
      include_source: true
