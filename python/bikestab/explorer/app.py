"""The explorer's web app: a small Starlette (ASGI) app served by uvicorn.

Routes: ``/`` (the page), ``/static/*`` (its script and style, and Plotly.js from the
``plotly`` package), ``/api/defaults``, ``/api/bike``, ``/api/compute``,
``/api/export.toml``, ``/api/export.csv``, ``/healthz``. Every ``/api`` route answers
bad input with a message (HTTP 200 with ``ok: false`` from ``compute``, 422 from the
downloads, 400 for a body that is not JSON, 413 for one over :data:`MAX_BODY` bytes, 503
when :data:`MAX_WAITING` requests already wait); an unexpected exception becomes a 500
answer, never a dead server.

Under load: a body is counted while it streams in (a ``Content-Length`` over the limit is
refused before any of it is read), and the work of a request (JSON parsing, the
computation, the answer's encoding) runs in a pool of :data:`WORKERS` threads (the core
releases the GIL), so ``/healthz`` and the page stay responsive during a burst or a slow
upload. A client that goes away before its answer is dropped without a log line.
"""

from __future__ import annotations

import functools
import json
import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import anyio
import anyio.to_thread
from starlette.applications import Starlette
from starlette.requests import ClientDisconnect, Request
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from bikestab._bpcompat import TRIANGLE_K
from bikestab.explorer import compute as C

STATIC = Path(str(resources.files("bikestab.explorer") / "static"))
#: Largest request body [bytes]: an upload of :data:`compute.MAX_UPLOAD` characters as JSON.
MAX_BODY = 2 * C.MAX_UPLOAD
#: Threads that compute (the machine's cores are few; the core itself is fast).
WORKERS = 2
#: Requests that may wait for a worker before new ones get 503.
MAX_WAITING = 64


class BodyTooLarge(Exception):
    """A request body over :data:`MAX_BODY` bytes (answered with 413)."""


def plotly_js() -> Path:
    """Plotly.js as shipped inside the ``plotly`` Python package (no CDN, no npm)."""
    import plotly

    path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
    if not path.is_file():  # pragma: no cover - a broken plotly install
        raise RuntimeError(f"plotly.min.js not found at {path}")
    return path


async def _body(request: Request) -> bytes:
    """The body, counted while it streams in; :class:`BodyTooLarge` as soon as it is over."""
    length = request.headers.get("content-length")
    if length is not None and length.strip().isdigit() and int(length) > MAX_BODY:
        raise BodyTooLarge
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY:
            raise BodyTooLarge
        chunks.append(chunk)
    return b"".join(chunks)


def _state(body: bytes) -> dict[str, Any]:
    try:
        state = json.loads(body or b"{}")
    except (json.JSONDecodeError, UnicodeDecodeError, RecursionError) as e:
        raise C.InputError({"form": f"request body is not JSON: {str(e)[:200]}"}) from None
    if not isinstance(state, dict):
        raise C.InputError({"form": "expected a JSON object"})
    return state


def _errors(e: Exception) -> dict[str, str]:
    return e.errors if isinstance(e, C.InputError) else {"form": str(e)}


class _Pool:
    """A bounded pool: at most :data:`WORKERS` running, :data:`MAX_WAITING` waiting."""

    def __init__(self) -> None:
        self.limiter: anyio.CapacityLimiter | None = None
        self.waiting = 0

    async def run(self, fn: Callable[[], Response]) -> Response:
        if self.limiter is None:  # made inside the event loop
            self.limiter = anyio.CapacityLimiter(WORKERS)
        if self.waiting >= MAX_WAITING:
            return JSONResponse({"ok": False, "errors": {"form": "server busy: try again"}}, status_code=503)
        self.waiting += 1
        try:
            return await anyio.to_thread.run_sync(fn, limiter=self.limiter)
        finally:
            self.waiting -= 1


_POOL = _Pool()


def _endpoint(work: Callable[[bytes], Response]) -> Callable[[Request], Any]:
    """An API route: read the body (size-checked), then ``work(body)`` in the pool."""

    @functools.wraps(work)
    async def endpoint(request: Request) -> Response:
        try:
            body = await _body(request)
        except BodyTooLarge:
            msg = f"request larger than {MAX_BODY} bytes"
            return JSONResponse(
                {"ok": False, "errors": {"form": msg}}, status_code=413, headers={"Connection": "close"}
            )
        except ClientDisconnect:
            return Response(status_code=400)  # nobody is listening
        return await _POOL.run(lambda: work(body))

    return endpoint


async def index(request: Request) -> Response:
    return FileResponse(STATIC / "index.html", media_type="text/html")


async def plotly(request: Request) -> Response:
    return FileResponse(plotly_js(), media_type="text/javascript")


async def api_defaults(request: Request) -> Response:
    return JSONResponse(C.defaults())


def api_bike(body: bytes, strict: bool | float) -> Response:
    """The controls' values of a bundled or uploaded vehicle: its bicycle, and its own
    tyre, compliance and damper (``params``, ``tyre``, ``compliance``, ``c_delta``)."""
    try:
        veh = C.base_vehicle(_state(body).get("bike"), strict)
    except (ValueError, TypeError) as e:
        return JSONResponse({"ok": False, "errors": {"bike": "; ".join(_errors(e).values())}})
    return JSONResponse({"ok": True, "name": veh.bike.name, **C.vehicle_controls(veh)})


def api_compute(body: bytes, strict: bool | float) -> Response:
    t0 = time.perf_counter()
    try:
        state = _state(body)
    except (ValueError, TypeError) as e:
        return JSONResponse({"ok": False, "errors": _errors(e)}, status_code=400)
    out = C.compute(state, strict)
    out["compute_ms"] = 1e3 * (time.perf_counter() - t0)
    return JSONResponse(out)


def _download(kind: str) -> Callable[[bytes, bool | float], Response]:
    make, media, suffix = {
        "toml": (C.export_toml, "application/toml", "toml"),
        "csv": (C.export_csv, "text/csv", "csv"),
    }[kind]

    def work(body: bytes, strict: bool | float) -> Response:
        try:
            state = _state(body)
            text = make(state, strict)
            name = C.parse(state, strict).bike.name
        except (ValueError, TypeError) as e:
            return JSONResponse({"ok": False, "errors": _errors(e)}, status_code=422)
        safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name) or "bicycle"
        filename = f"{safe}.{suffix}" if kind == "toml" else f"{safe}_eigenvalues.csv"
        return PlainTextResponse(
            text, media_type=media, headers={"Content-Disposition": f'attachment; filename="{filename}"'}
        )

    work.__name__ = f"export_{kind}"
    return work


async def healthz(request: Request) -> Response:
    return PlainTextResponse("ok")


async def server_error(request: Request, exc: Exception) -> Response:
    return JSONResponse({"ok": False, "errors": {"form": f"internal error: {exc!r}"}}, status_code=500)


def create_app(strict: bool | float = TRIANGLE_K) -> Starlette:
    """The explorer as an ASGI app (``uvicorn bikestab.explorer.app:create_app --factory``).

    Parameters
    ----------
    strict : bool or float, default 3.0
        How an uploaded file's inertias that violate a triangle inequality load (as for
        :meth:`bikestab.Vehicle.load`): K standard uncertainties accepted, False any (with
        a warning), True none.

    Returns
    -------
    starlette.applications.Starlette
        The app: the page, its static files and the ``/api/`` routes.

    Examples
    --------
    >>> app = create_app(strict=False)
    >>> sorted(r.path for r in app.routes if r.path.startswith("/api/"))
    ['/api/bike', '/api/compute', '/api/defaults', '/api/export.csv', '/api/export.toml']
    """

    def post(path: str, work: Callable[..., Response]) -> Route:
        return Route(path, _endpoint(functools.partial(work, strict=strict)), methods=["POST"], name=work.__name__)

    routes = [
        Route("/", index),
        Route("/healthz", healthz),
        Route("/favicon.ico", lambda request: Response(status_code=204)),
        Route("/static/plotly.min.js", plotly),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
        Route("/api/defaults", api_defaults),
        post("/api/bike", api_bike),
        post("/api/compute", api_compute),
        post("/api/export.toml", _download("toml")),
        post("/api/export.csv", _download("csv")),
    ]
    return Starlette(routes=routes, exception_handlers={Exception: server_error})


def serve(host: str = "127.0.0.1", port: int = 8050, log_level: str = "warning",
          strict: bool | float = TRIANGLE_K) -> None:  # fmt: skip
    """Run the explorer until interrupted (uploads read under ``strict``, :func:`create_app`)."""
    import uvicorn

    print(f"bikestab explorer on http://{host}:{port}/ (Ctrl-C stops)", flush=True)
    uvicorn.run(create_app(strict), host=host, port=port, log_level=log_level)
