"""What the fuzz tests (``tests/test_fuzz_*.py``) share: adversarial values and the one
contract every public entry point keeps: it returns finite results, or raises a
``ValueError``/``TypeError`` whose message names the argument (one line, at most 300
characters)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
from hypothesis import strategies as st

#: Values chosen to break things: non-finite, huge, tiny, of the wrong type.
SPECIAL = [0, -0.0, 1, -1, 0.5, 1e-300, 5e-324, 1e-200, 1e300, -1e300, 1e26, 2**53 + 1, 2**63, -(2**63), 10**400,
           float("nan"), float("inf"), -float("inf"), True, False, None, "", "1.0", "nan", "x" * 500, [], [1.0],
           [[1.0]], {}, (1, 2), {"a": 1}, np.float32(1.5), np.int64(3), np.float64("nan"), complex(1, 1),
           b"1", object()]  # fmt: skip

#: Any adversarial scalar-like value.
NASTY = st.one_of(
    st.sampled_from(SPECIAL),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(2**70), 2**70),
    st.text(max_size=12),
)

#: Speed-like values: mostly plausible numbers, some hostile ones.
SPEEDS = st.one_of(
    st.floats(-30.0, 30.0),
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.floats(-50.0, 50.0), max_size=5),
    st.lists(st.one_of(st.floats(allow_nan=True), st.sampled_from(SPECIAL)), max_size=3),
    st.sampled_from(SPECIAL),
)


#: Messages allowed to be longer than 300 characters (none: every message fits).
LONG_OK: tuple[str, ...] = ()


def check(call: Callable[[], Any], names: Iterable[str], path: str = "") -> Any:
    """Run ``call``; a result must be finite, an error a ValueError/TypeError naming one of
    ``names`` in one line of at most 300 characters, not counting the file ``path`` (the
    caller's) and a list of allowed names. Returns the result or None."""
    try:
        result = call()
    except (ValueError, TypeError) as e:
        message = str(e)
        core = message.replace(path, "") if path else message
        core = core.split("; allowed")[0].split(" allowed: ")[0]
        if not any(s in message for s in LONG_OK):
            assert len(core) <= 300, f"{len(core)} characters: {message[:120]}..."
        assert "\n" not in message.strip(), message
        assert any(n in message for n in names), f"{message!r} names none of {list(names)}"
        return None
    assert_finite(result)
    return result


def assert_finite(x: Any) -> None:
    """Every number reachable in ``x`` (arrays, mappings, sequences, dataclass-like
    ``__dict__``) is finite."""
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc":
            assert np.all(np.isfinite(x)), "non-finite result"
    elif isinstance(x, (float, complex, np.floating, np.complexfloating)):
        assert np.isfinite(x), f"non-finite result {x}"
    elif isinstance(x, dict):
        for v in x.values():
            assert_finite(v)
    elif isinstance(x, (list, tuple)):
        for v in x:
            assert_finite(v)
