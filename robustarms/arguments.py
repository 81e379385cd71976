"""The command-line argument types and output checks shared by every package's subcommands
(``robustarms.eval.commands``, ``robustarms.train.commands``): argparse types that name what was wrong
and what is allowed, and the checks every command makes on its outputs before any work."""

from __future__ import annotations

import argparse
import ast
import os

from robustarms.environment import can_create_in


class HELP(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Defaults shown after every option (unless its help states its own); descriptions keep their line breaks."""

    def _get_help_string(self, action):
        text = action.help or ""
        return text if "default" in text else super()._get_help_string(action)


def env_kwarg(text: str) -> tuple[str, object]:
    """``key=value`` with the value read as a Python literal where it is one (else the plain string)."""
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"--env-kwarg expects key=value, found {text!r}")
    key, value = text.split("=", 1)
    if not key.isidentifier():
        raise argparse.ArgumentTypeError(f"--env-kwarg expects key=value with a keyword name, found {text!r}")
    try:
        return key, ast.literal_eval(value)
    except (ValueError, SyntaxError):
        return key, value  # a plain string such as disturbance=paper


def kwargs_of(pairs: list[tuple[str, object]]) -> dict:
    """The ``--env-kwarg`` pairs as keywords; a key given twice is refused (which value was meant?)."""
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"--env-kwarg {key} is given twice ({out[key]!r}, then {value!r}); give it once")
        out[key] = value
    return out


def names(text: str, what: str, allow_empty: bool = False) -> list[str]:
    """A comma-separated list of ids or policy names; a name given twice is refused (it would be scored twice
    into one row). Empty entries are dropped where ``allow_empty`` (the caller refuses an empty list)."""
    items = [p.strip() for p in text.split(",")]
    items = [p for p in items if p] if allow_empty else items
    repeated = sorted({p for p in items if items.count(p) > 1})
    if repeated:
        raise ValueError(f"{what} names {', '.join(map(repr, repeated))} more than once; list each once")
    return items


def check_address(backend: str, address: str | None) -> None:
    """``--address`` is the Ray cluster's: refused with the local backend, which would ignore it."""
    if address is not None and backend != "ray":
        raise ValueError(f"--address {address!r} is a Ray cluster address, used only with --backend ray (found "
                         f"--backend {backend})")


def _integer(text: str, low: int) -> int:
    """``text`` as an integer >= ``low``, or argparse's error naming both."""
    try:
        value = int(text)
    except ValueError:
        value = low - 1
    if value < low:
        raise argparse.ArgumentTypeError(f"expected an integer >= {low}, found {text!r}")
    return value


def positive_int(text: str) -> int:
    return _integer(text, 1)


def check_writable(path: str | None, what: str, folder: bool = False) -> None:
    """Refuse, before any work, an output that cannot be written: a folder where a file is meant (or
    a file where a folder is), or a location without write permission."""
    if path is None:
        return
    if os.path.exists(path):
        if folder != os.path.isdir(path):
            found, expected = ("a file", "a folder") if folder else ("a folder", "a file")
            raise ValueError(f"{what} {path!r} is {found}; expected {expected}")
        if not os.access(path, os.W_OK):
            raise ValueError(f"{what} {path!r} is not writable")
        return
    parent = os.path.dirname(os.path.abspath(path))
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent) or not can_create_in(parent):
        raise ValueError(f"{what} {path!r} cannot be created: {parent!r} is not a writable folder")


def check_distinct(outputs: dict[str, str | None], inputs: dict[str, str | None] | None = None) -> None:
    """Refuse, before any work, two outputs that are one file, or an output that is an input (paths
    resolved, symlinks followed): writing one would destroy the other. Keys name the options."""
    resolved = lambda items: [(what, os.path.realpath(p)) for what, p in items if p is not None]  # noqa: E731
    outs, ins = resolved(outputs.items()), resolved((inputs or {}).items())
    for i, (what, path) in enumerate(outs):
        for other, other_path in outs[:i] + ins:
            if path == other_path:
                raise ValueError(f"{what} and {other} are the same file ({path}); writing one would destroy the "
                                 f"other: give them different paths")


def seed(text: str) -> int:
    return _integer(text, 0)
