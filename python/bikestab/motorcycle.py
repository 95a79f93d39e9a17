"""Deprecated alias of :mod:`bikestab.studies.motorcycle` (the module moved there; importing this warns)."""

from bikestab._moved import alias

alias(__name__)
