# The documentation site: `make docs` (mkdocs build --strict, offline) writes build/site/.
site_name: quadnn
site_description: Geometric adaptive neural-network control of quadrotors in wind (Bisheban & Lee)
docs_dir: docs
site_dir: build/site
theme:
  name: readthedocs   # built into mkdocs: no download, no extra theme package
  navigation_depth: 3
use_directory_urls: false
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Model: model.md
  - Flying and sweeping: usage.md
  - Results: results.md
  - Reliability: reliability.md
  - The FMU: fmu.md
  - Extending: extending.md
  - Speed: speed.md
  - Choices: choices.md
  - API reference: api.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - tables
  - toc:
      permalink: true
