# pre-commit install: the checks tests/test_style.py makes, before each commit,
# with the tools tools/install.sh installs (no download of their own)
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --fix
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format
        language: system
        types: [python]
      - id: snakefmt
        name: snakefmt
        entry: snakefmt
        language: system
        files: ^(Snakefile|workflow/rules/.*\.smk)$
