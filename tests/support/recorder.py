"""A stand-in for a panel's layout that records what it is asked to draw (panels cannot
draw in the ``bpy`` module: there is no window), so a test can call a panel's ``draw``."""

from __future__ import annotations

import types


class Recorder:
    """A stand-in for a panel's layout that records what it is asked to draw."""

    def __init__(self, log):
        self.log = log

    def __getattr__(self, name):
        def call(*args, **kwargs):
            entry = types.SimpleNamespace(kind=name, args=args, kwargs=kwargs)
            self.log.append(entry)
            if name == "operator":
                return entry
            return Recorder(self.log)

        return call

    def __setattr__(self, name, value):
        if name == "log":
            object.__setattr__(self, name, value)
