"""The JSON Schemas of gvfit, installed as the package ``gvfit._schemas``.

This file only makes ``data_schemas/`` an importable package (see ``pyproject.toml``); the
schemas are read with ``gvfit.data.schemas.load_schema``.
"""
