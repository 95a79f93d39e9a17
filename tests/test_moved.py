"""The modules that moved into ``bikestab.studies`` and ``bikestab.cli`` still import at
their old paths, with a DeprecationWarning naming the new path, as the same module."""

from __future__ import annotations

import importlib
import subprocess
import sys
from pathlib import Path

import pytest

import bikestab
from bikestab._moved import MOVED

#: Old path -> names that callers of today import from it.
USED = {
    "bikestab.grid": ["grid", "grid_from_spec", "evaluate_chunk", "MODELS"],
    "bikestab.factorial": ["run_factorial", "INDEX_FIELDS", "write_outputs", "write_report", "_parameter_arrays"],
    "bikestab.doe": ["FactorialDesign", "Factor", "analyse"],
    "bikestab.ebike": ["run", "summary", "stability"],
    "bikestab.motorcycle": ["run", "summary", "mode_table"],
    "bikestab.study_plots": ["plot_battery_map", "plot_stable_bands", "plot_motorcycle"],
    "bikestab.study_cli": ["register"],
    "bikestab.docs": ["build", "run_examples"],
}


def test_every_move_is_listed() -> None:
    assert set(USED) == set(MOVED)


@pytest.mark.parametrize(("old", "new"), sorted(MOVED.items()))
def test_old_path_warns_and_is_the_new_module(old: str, new: str, monkeypatch: pytest.MonkeyPatch) -> None:
    module = importlib.import_module(new)
    monkeypatch.delitem(sys.modules, old, raising=False)
    monkeypatch.delattr(bikestab, old.split(".")[1], raising=False)
    with pytest.warns(DeprecationWarning, match=rf"^{old} is deprecated: it moved to {new}; import that instead$") as w:
        alias = importlib.import_module(old)
    assert len(w) == 1 and w[0].filename == __file__  # shown where the old path is imported
    assert alias is module
    for name in USED[old]:
        assert getattr(alias, name) is getattr(module, name)


def test_from_import_of_an_old_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """``from bikestab import grid`` (the form of today's tests) gives the new module too."""
    from bikestab.studies import grid as new

    monkeypatch.delitem(sys.modules, "bikestab.grid", raising=False)
    monkeypatch.delattr(bikestab, "grid", raising=False)
    with pytest.warns(DeprecationWarning, match="bikestab.studies.grid") as w:
        from bikestab import grid
    assert grid is new and w[0].filename == __file__


def test_old_path_in_a_fresh_interpreter() -> None:
    """What a user's script sees: the warning (shown in ``__main__`` by default) names the
    script's line, and the old import still works."""
    code = "from bikestab.doe import FactorialDesign\nprint(FactorialDesign.__module__)\n"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                          cwd=Path(__file__).parent)  # fmt: skip
    assert proc.stdout == "bikestab.studies.doe\n"
    assert "<string>:1: DeprecationWarning: bikestab.doe is deprecated: it moved to bikestab.studies.doe" in proc.stderr


def test_new_studies_package_keeps_the_batch_functions() -> None:
    from bikestab import studies
    from bikestab.studies import batch

    assert studies.evaluate_points is batch.evaluate_points
    assert studies.parameter_arrays is batch.parameter_arrays


def test_cli_package_keeps_its_entry_points() -> None:
    import bikestab.cli
    from bikestab.cli import commands

    assert bikestab.cli.main is commands.main and bikestab.cli.build_parser is commands.build_parser
    assert bikestab.cli.load_bike("benchmark") == bikestab.Bicycle.benchmark()
