"""Placeholder until the star pipeline lands."""
