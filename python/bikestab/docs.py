"""Deprecated alias of :mod:`bikestab.cli.docs` (the module moved there; importing this warns)."""

from bikestab._moved import alias

alias(__name__)
