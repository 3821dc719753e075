"""Message helpers of the loader: the closest valid name, and the list of valid ones."""
from __future__ import annotations

import difflib


def suggest(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    if not close and word.upper() in choices:
        close = [word.upper()]
    return f" (did you mean '{close[0]}'?)" if close else ""


def valid(choices) -> str:
    choices = list(choices)
    return "valid: " + (", ".join(choices) if choices else "(none)")
