site_name: bikestab
site_description: Exact and fast linear stability analysis of bicycles and motorcycles (Rust core)
docs_dir: docs
site_dir: site
repo_url: ""
theme:
  name: material
  font: false          # no web fonts: the site works offline
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Coming from BicycleParameters: bicycleparameters.md
  - Models:
      - Model reference: models.md
      - The extended model: extended_model.md
  - Modes and indexes: indexes.md
  - Studies:
      - Overview: studies.md
      - E-bike design: ebike_study.md
      - Motorcycle: motorcycle_study.md
      - Time domain: time_domain.md
      - Uncertainty and sensitivity: uncertainty.md
  - Live explorer: explorer.md
  - Gallery: gallery/index.md
  - Limits and errors: limits.md
  - Performance: performance.md
  - Design: design.md
  - API reference: api.md
markdown_extensions:
  - admonition
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight
  - tables
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            members_order: source
            merge_init_into_class: true
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
validation:
  links:
    # docs/extended_model.md links to tools/derive_extended.py in the repository,
    # outside the site: report such links, do not fail on them.
    not_found: info
