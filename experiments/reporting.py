"""Moved to `starplanner.tables` (the study's reports need it in the installed package)."""

from starplanner.tables import markdown_table, save_figure, write_table  # noqa: F401
