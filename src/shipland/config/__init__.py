"""Scenario configuration: validated TOML into frozen dataclasses, shipped scenarios, docs."""
