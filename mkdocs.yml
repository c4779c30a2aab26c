# The documentation site: `make docs` builds it into build/site; `make test` builds it
# with --strict (every warning, e.g. a broken link or a docstring griffe cannot read, fails).
site_name: dsttr
site_description: Type Theory with Records, Dynamic Syntax and visually grounded word learning through dialogue
docs_dir: docs
site_dir: build/site
strict: true
# docs/dev/ holds the team's working notes, not documentation.
exclude_docs: |
  dev/
  *.py
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

# The API reference pages name a package; docs/hooks.py expands each into one
# mkdocstrings entry per name of that package's __all__, so the reference follows the code.
hooks:
  - docs/hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - docs/griffe_doctests.py:DoctestFences
            # Our docstrings are plain prose with doctests, not Google/NumPy sections.
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2

nav:
  - Home: index.md
  - Tutorials:
      - TTR for semanticists: tutorials/ttr.md
      - Writing a grammar: tutorials/writing-a-grammar.md
      - Seeing a grammar at work: tutorials/grammar-view.md
      - Dialogue and generation: tutorials/dialogue.md
      - Running the study: tutorials/study.md
  - Guides:
      - Grammar test files: grammar-tests.md
      - The tutoring app: app.md
      - Extending the study: extending.md
  - API reference:
      - ttr: reference/ttr.md
      - ds_grammar: reference/ds_grammar.md
      - ds_grammar.engine: reference/ds_grammar.engine.md
      - ds_grammar.grammar: reference/ds_grammar.grammar.md
      - ds_grammar.dialogue: reference/ds_grammar.dialogue.md
      - ds_grammar.generation: reference/ds_grammar.generation.md
      - ds_grammar.testing: reference/ds_grammar.testing.md
      - grounding: reference/grounding.md
      - tutoring: reference/tutoring.md
      - tutoring.app: reference/tutoring.app.md
