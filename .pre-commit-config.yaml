# pre-commit install   (then the hooks run on every commit; `pre-commit run -a` runs them all)
ci:
  autoupdate_commit_msg: "chore: update pre-commit hooks"
  autofix_commit_msg: "style: pre-commit fixes"
  autoupdate_schedule: monthly
  skip: [typecheck] # needs the project's own environment (NumPy, SymPy stubs)

# The paper's source is kept verbatim; the derivation document and the kernels are generated
# (tests check that both are current).
exclude: ^(symbolic/parsing/mu-model\.tex|derivations/.*\.tex|numeric/_kernels\.py)$

repos:
  - repo: https://github.com/pre-commit/pre-commit-hooks
    rev: v6.0.0
    hooks:
      - id: check-added-large-files
      - id: check-merge-conflict
      - id: check-toml
      - id: check-yaml
      - id: end-of-file-fixer
      - id: trailing-whitespace
        args: [--markdown-linebreak-ext=md]

  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff-check
        args: [--fix, --show-fixes]
      - id: ruff-format
        types_or: [python, pyi, jupyter, markdown]

  - repo: https://github.com/pre-commit/pygrep-hooks
    rev: v1.10.0
    hooks:
      - id: rst-backticks
      - id: rst-directive-colons
      - id: rst-inline-touching-normal

  - repo: https://github.com/codespell-project/codespell
    rev: v2.4.3
    hooks:
      - id: codespell
        additional_dependencies: ["tomli; python_version<'3.11'"]

  - repo: https://github.com/rvben/rumdl-pre-commit
    rev: v0.3.5
    hooks:
      - id: rumdl

  - repo: local
    hooks:
      - id: typecheck
        name: mypy (bash .ci/typecheck)
        entry: bash .ci/typecheck
        language: system
        types_or: [python, pyi]
        pass_filenames: false
