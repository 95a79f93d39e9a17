"""The explorer's web app: a small Starlette (ASGI) app served by uvicorn.

Routes: ``/`` (the page), ``/static/*`` (its script and style, and Plotly.js from the
``plotly`` package), ``/api/defaults``, ``/api/bike``, ``/api/compute``,
``/api/export.toml``, ``/api/export.csv``, ``/healthz``. Every ``/api`` route answers
bad input with a message (HTTP 200 with ``ok: false`` from ``compute``, 422 from the
downloads, 400 for a body that is not JSON); an unexpected exception becomes a 500
answer, never a dead server.
"""

from __future__ import annotations

import json
import time
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from bikestab.explorer import compute as C

STATIC = Path(str(resources.files("bikestab.explorer") / "static"))
MAX_BODY = 2 * C.MAX_UPLOAD


def plotly_js() -> Path:
    """Plotly.js as shipped inside the ``plotly`` Python package (no CDN, no npm)."""
    import plotly

    path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
    if not path.is_file():  # pragma: no cover - a broken plotly install
        raise RuntimeError(f"plotly.min.js not found at {path}")
    return path


async def _state(request: Request) -> dict[str, Any]:
    body = await request.body()
    if len(body) > MAX_BODY:
        raise C.InputError({"form": f"request larger than {MAX_BODY} bytes"})
    try:
        state = json.loads(body or b"{}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise C.InputError({"form": f"request body is not JSON: {e}"}) from None
    if not isinstance(state, dict):
        raise C.InputError({"form": "expected a JSON object"})
    return state


def _errors(e: Exception) -> dict[str, str]:
    return e.errors if isinstance(e, C.InputError) else {"form": str(e)}


async def index(request: Request) -> Response:
    return FileResponse(STATIC / "index.html", media_type="text/html")


async def plotly(request: Request) -> Response:
    return FileResponse(plotly_js(), media_type="text/javascript")


async def api_defaults(request: Request) -> Response:
    return JSONResponse(C.defaults())


async def api_bike(request: Request) -> Response:
    """The controls' values of a bundled or uploaded vehicle: its bicycle, and its own
    tyre, compliance and damper (``params``, ``tyre``, ``compliance``, ``c_delta``)."""
    try:
        state = await _state(request)
        veh = C.base_vehicle(state.get("bike"))
    except (ValueError, TypeError) as e:
        return JSONResponse({"ok": False, "errors": {"bike": "; ".join(_errors(e).values())}})
    return JSONResponse({"ok": True, "name": veh.bike.name, **C.vehicle_controls(veh)})


async def api_compute(request: Request) -> Response:
    t0 = time.perf_counter()
    try:
        state = await _state(request)
    except (ValueError, TypeError) as e:
        return JSONResponse({"ok": False, "errors": _errors(e)}, status_code=400)
    out = C.compute(state)
    out["compute_ms"] = 1e3 * (time.perf_counter() - t0)
    return JSONResponse(out)


def _download(kind: str):  # noqa: ANN202
    make, media, suffix = {
        "toml": (C.export_toml, "application/toml", "toml"),
        "csv": (C.export_csv, "text/csv", "csv"),
    }[kind]

    async def endpoint(request: Request) -> Response:
        try:
            state = await _state(request)
            text = make(state)
            name = C.parse(state).bike.name
        except (ValueError, TypeError) as e:
            return JSONResponse({"ok": False, "errors": _errors(e)}, status_code=422)
        safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name) or "bicycle"
        filename = f"{safe}.{suffix}" if kind == "toml" else f"{safe}_eigenvalues.csv"
        return PlainTextResponse(
            text, media_type=media, headers={"Content-Disposition": f'attachment; filename="{filename}"'}
        )

    return endpoint


async def healthz(request: Request) -> Response:
    return PlainTextResponse("ok")


async def server_error(request: Request, exc: Exception) -> Response:
    return JSONResponse({"ok": False, "errors": {"form": f"internal error: {exc!r}"}}, status_code=500)


def create_app() -> Starlette:
    """The explorer as an ASGI app (``uvicorn bikestab.explorer.app:create_app --factory``)."""
    routes = [
        Route("/", index),
        Route("/healthz", healthz),
        Route("/favicon.ico", lambda request: Response(status_code=204)),
        Route("/static/plotly.min.js", plotly),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
        Route("/api/defaults", api_defaults),
        Route("/api/bike", api_bike, methods=["POST"]),
        Route("/api/compute", api_compute, methods=["POST"]),
        Route("/api/export.toml", _download("toml"), methods=["POST"]),
        Route("/api/export.csv", _download("csv"), methods=["POST"]),
    ]
    return Starlette(routes=routes, exception_handlers={Exception: server_error})


def serve(host: str = "127.0.0.1", port: int = 8050, log_level: str = "warning") -> None:
    """Run the explorer until interrupted."""
    import uvicorn

    print(f"bikestab explorer on http://{host}:{port}/ (Ctrl-C stops)", flush=True)
    uvicorn.run(create_app(), host=host, port=port, log_level=log_level)
