"""The TOML specification of ``bikestab study sobol SPEC.toml`` and the files it writes.

Layout::

    bike = "benchmark"          # bundled name or vehicle/bicycle file
    model = "extended"          # whipple, extended or rigid (default: the vehicle's own)
    method = "sobol"            # or "morris"
    n = 1024                    # sobol: base samples (power of 2); morris: trajectories
    seed = 0
    speeds = [0.0, 25.0]        # range of the indexes [m/s]
    outputs = ["self_stability_area", "wobble_area"]   # default: DEFAULT_OUTPUTS
    preset = "doria2017"        # optional: the nine Doria & Roa factors, uniform low-high
    relative = { names = ["c", "lam"], rel = 0.02 }    # optional: nominal (1 +/- rel)
    chunk_size = 2048
    [factors]                   # any bicycle, tyre or compliance parameter, or c_delta
    C_alpha = { low = 9.565, high = 15.941 }           # uniform
    k_beta = { mean = 2800.0, std = 200.0 }            # normal
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bikestab._bpcompat import TRIANGLE_K
from bikestab.errors import invalid, shorten
from bikestab.loading import read_toml
from bikestab.studies import sensitivity
from bikestab.vehicle import Vehicle

ALLOWED = ("bike", "model", "method", "n", "seed", "speeds", "outputs", "preset", "relative", "chunk_size", "factors",
           "rtol")  # fmt: skip


def load_spec(path: str | Path, strict: bool | float = TRIANGLE_K) -> dict[str, Any]:
    """Read and check a sensitivity specification.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file.
    strict : bool or float, default 3.0
        The inertia rule for a parameter file named by ``bike``, as for :meth:`Vehicle.load`
        (``False``: any inertias, with a warning; a number K: K standard uncertainties).

    Returns
    -------
    dict
        Keyword arguments: ``method``, ``vehicle`` (the ``bike`` as written), ``base`` (the
        loaded :class:`~bikestab.vehicle.Vehicle`), ``factors`` (list of Factor) and the
        options of :func:`~bikestab.studies.sensitivity.sobol` or ``morris``.

    Raises
    ------
    InvalidParameterError
        An unknown key or a value of the wrong type (the message names the file).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = Path(tmp) / "s.toml"
    ...     _ = p.write_text('bike = "benchmark"' + chr(10) + 'n = 8' + chr(10) + '[factors]' + chr(10)
    ...                      + 'c = { low = 0.07, high = 0.09 }')
    ...     s = load_spec(p)
    >>> s["method"], s["n"], [f.name for f in s["factors"]]
    ('sobol', 8, ['c'])
    """
    p = Path(path)
    doc = read_toml(p, "sensitivity spec")
    unknown = sorted(set(doc) - set(ALLOWED))
    if unknown:
        raise invalid(f"{p}: {unknown[0]}", unknown[0], ALLOWED, f"{p}: unknown key(s) {unknown}; allowed: "
                      f"{', '.join(ALLOWED)}")  # fmt: skip

    def typed(key: str, kind: type | tuple[type, ...], default: Any) -> Any:
        v = doc.get(key, default)
        if v is not None and (isinstance(v, bool) or not isinstance(v, kind)):
            raise invalid(f"{p}: {key}", v, f"must be {getattr(kind, '__name__', 'a number')}, got "
                          f"{type(v).__name__} {shorten(v)}")  # fmt: skip
        return v

    method = typed("method", str, "sobol")
    if method not in ("sobol", "morris"):
        raise invalid(f"{p}: method", method, ("sobol", "morris"))
    factors: list[sensitivity.Factor] = []
    bike = typed("bike", str, "benchmark")
    base = Vehicle.load(bike, strict=strict)
    model = typed("model", str, None)
    preset = typed("preset", str, None)
    if preset is not None:
        if preset != "doria2017":
            raise invalid(f"{p}: preset", preset, ("doria2017",))
        factors += sensitivity.doria_factors()
    rel = typed("relative", dict, None)
    if rel is not None:
        names = rel.get("names")
        if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
            raise invalid(f"{p}: relative.names", names, "a list of parameter names")
        r = rel.get("rel", 0.02)
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not 0 < r < 1:
            raise invalid(f"{p}: relative.rel", r, "a number in (0, 1)")
        factors += sensitivity.factors_from(sensitivity.relative_factors(base, names, float(r), model))
    table = typed("factors", dict, {})
    if table:
        try:
            factors += sensitivity.factors_from(table)
        except ValueError as e:
            raise invalid(f"{p}: factors", table, str(e), f"{p}: {e}") from None
    if not factors:
        raise invalid(f"{p}: factors", {}, "a [factors] table, preset or relative", f"{p}: no factors (give a "
                      f"[factors] table, preset = \"doria2017\" or relative = {{names = [...]}})")  # fmt: skip
    names = [f.name for f in factors]
    dup = sorted({x for x in names if names.count(x) > 1})
    if dup:
        raise invalid(f"{p}: factors", dup, "each parameter once", f"{p}: factor(s) {dup} given twice")
    speeds = typed("speeds", list, [0.0, 25.0])
    if len(speeds) != 2 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in speeds):
        raise invalid(f"{p}: speeds", speeds, "[v_min, v_max] in m/s")
    outputs = typed("outputs", list, None)
    out = {"method": method, "vehicle": bike, "base": base, "factors": factors, "model": model,
           "n": typed("n", int, 1024 if method == "sobol" else 20), "seed": typed("seed", int, 0),
           "speeds": (float(speeds[0]), float(speeds[1])), "outputs": outputs,
           "chunk_size": typed("chunk_size", int, 2048),
           "rtol": float(typed("rtol", (int, float), sensitivity.STUDY_RTOL))}  # fmt: skip
    return out


def run_spec(path: str | Path | dict[str, Any], checkpoint: Any = None, client: Any = None,
             threads: int | None = None, progress: bool | None = None,
             strict: bool | float = TRIANGLE_K) -> sensitivity.SensitivityResult:  # fmt: skip
    """Run the study of a specification file (:func:`load_spec`).

    Parameters
    ----------
    path : str or pathlib.Path or dict
        The TOML file, or what :func:`load_spec` read from one (not read again).
    checkpoint, client, threads, progress
        As :func:`~bikestab.studies.sensitivity.sobol`.
    strict : bool or float, default 3.0
        The inertia rule for the spec's ``bike`` file (:func:`load_spec`; unused with a dict).

    Returns
    -------
    SensitivityResult

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = Path(tmp) / "s.toml"
    ...     _ = p.write_text('method = "morris"' + chr(10) + 'n = 2' + chr(10) + 'outputs = ["weave_speed"]'
    ...                      + chr(10) + '[factors]' + chr(10) + 'c = { low = 0.07, high = 0.09 }')
    ...     r = run_spec(p, progress=False)
    >>> r.method, r.meta["runs"]
    ('morris', 4)
    """
    s = dict(path) if isinstance(path, dict) else load_spec(path, strict)
    s.pop("vehicle")
    method, n = s.pop("method"), s.pop("n")
    fn = sensitivity.sobol if method == "sobol" else sensitivity.morris
    kw = {"n": n} if method == "sobol" else {"trajectories": n}
    return fn(s.pop("base"), s.pop("factors"), **kw, **s, checkpoint=checkpoint, client=client, threads=threads,
              progress=progress)  # fmt: skip


def write_outputs(result: sensitivity.SensitivityResult, out: str | Path) -> list[Path]:
    """Write ``indices.csv``, ``samples.csv`` and the figures of a study to a folder.

    Parameters
    ----------
    result : SensitivityResult
    out : str or pathlib.Path
        Output folder (created).

    Returns
    -------
    list of pathlib.Path
        The files written.

    Examples
    --------
    >>> import tempfile
    >>> r = sensitivity.morris("benchmark", {"c": {"low": 0.07, "high": 0.09}}, trajectories=2,
    ...                        outputs=["weave_speed"], progress=False)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     print([f.name for f in write_outputs(r, tmp)])
    ['indices.csv', 'samples.csv', 'morris.png']
    """
    from bikestab.studies import sensitivity_figures as figs

    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    written = [d / "indices.csv", d / "samples.csv"]
    result.indices.to_csv(written[0], float_format="%.6g")
    result.samples.to_csv(written[1], index=False, float_format="%.12g")
    if result.method == "sobol":
        written.append(figs.save(figs.sobol_bars(result), d / "sobol.png"))
        written.append(figs.save(figs.convergence(result), d / "sobol_convergence.png"))
    else:
        written.append(figs.save(figs.morris_bars(result), d / "morris.png"))
    return written
