"""Requests: what the front ends ask for, and what a bake answers.

- :mod:`.options` -- :class:`BakeOptions`, one bake's settings;
- :mod:`.shot` -- shot files (TOML), many bakes in one file;
- :mod:`.presets` -- motion and timing presets (TOML data);
- :mod:`.report` -- the report of a bake.
"""
