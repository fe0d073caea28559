"""The one error a sweep that can't start gives: what was wrong, where, and what was expected."""
from __future__ import annotations


class SweepError(ValueError):
    """A sweep can't be run as asked (a bad --set, an unknown game or policy): the message says why."""
