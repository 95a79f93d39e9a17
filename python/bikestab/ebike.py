"""Deprecated alias of :mod:`bikestab.studies.ebike` (the module moved there; importing this warns)."""

from bikestab._moved import alias

alias(__name__)
