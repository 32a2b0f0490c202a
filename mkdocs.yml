site_name: rigsub
site_description: Rigorous numeric verification of C1 smoothness of subdivision surfaces at extraordinary vertices
copyright: MIT licence, the rigsub developers
docs_dir: docs
exclude_docs: |
  hooks/
site_dir: site
strict: true
theme:
  name: readthedocs
  navigation_depth: 3
hooks:
  - docs/hooks/readme.py
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Guides:
      - Usage: guides/usage.md
      - Verify your own scheme: guides/own-scheme.md
      - Boundaries and corners: guides/boundary.md
      - The library: guides/library.md
      - How the spectrum is certified: guides/spectrum.md
      - How the map is certified: guides/map.md
      - Performance: guides/benchmark.md
      - Layout: guides/layout.md
  - Reference:
      - API (rigsub, rigsub.api): reference/api.md
      - Kernel: reference/kernel.md
      - Checker: reference/checker.md
      - Exact algebra: reference/exact.md
      - Subdivision: reference/subdivision.md
      - Schemes: reference/schemes.md
      - Analysis: reference/analysis.md
      - Certificates: reference/certificate.md
      - Sweeps, store, report: reference/sweep.md
      - Command line and output: reference/interface.md
  - Changelog: changelog.md
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - docs/hooks/doctests.py
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: true
            signature_crossrefs: true
            show_if_no_docstring: true
