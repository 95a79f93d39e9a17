"""The explorer's HTTP layer: ``bikestab serve`` on a loopback port, plain HTTP."""

from __future__ import annotations

import json
import os
import urllib.request

import pytest

if os.environ.get("BIKESTAB_REQUIRE_BROWSER") != "1":
    pytest.importorskip("starlette", reason="the explorer needs the 'serve' extra")
    pytest.importorskip("uvicorn", reason="the explorer needs the 'serve' extra")

from explorer_server import post, running_server  # noqa: E402

from bikestab.bicycle import PARAMETER_NAMES  # noqa: E402


@pytest.fixture(scope="module")
def url():
    with running_server() as u:
        yield u


def get(url: str) -> bytes:
    with urllib.request.urlopen(url, timeout=30) as r:
        return r.read()


def test_page_and_assets(url):
    assert b"bikestab explorer" in get(url + "/")
    assert len(get(url + "/static/plotly.min.js")) > 1_000_000
    assert b"recompute" in get(url + "/static/explorer.js")


def test_compute_and_errors(url):
    status, _, body = post(url + "/api/compute", {"params": {"c": "0.1"}})
    r = json.loads(body)
    assert status == 200 and r["ok"] and r["text"]["weave_speed"].endswith(" m/s")
    _, _, body = post(url + "/api/compute", {"params": {"mB": "-5"}})
    assert json.loads(body)["errors"] == {"mB": "mB = -5: must be > 0"}
    status, _, body = post(url + "/api/compute", None, raw=b"{not json")
    assert status == 400 and "not JSON" in json.loads(body)["errors"]["form"]
    assert post(url + "/api/compute", [1, 2])[0] == 400
    # A body over the limit: tests/test_explorer_load.py (refused before it is read).
    assert get(url + "/healthz") == b"ok"  # still up


def test_bike_endpoint(url):
    r = json.loads(post(url + "/api/bike", {"bike": {"name": "pista_rider"}})[2])
    assert r["ok"] and r["name"] == "pista_rider"
    assert list(r["params"]) == list(PARAMETER_NAMES)  # all 26 have a control
    assert r["ranges"]["mB"] == [19.1225, 191.225, 0.3]  # the slider spans mB / 4 to 2.5 mB
    bad = json.loads(post(url + "/api/bike", {"bike": {"name": "penny_farthing"}})[2])
    assert not bad["ok"] and "no bundled bicycle 'penny_farthing'" in bad["errors"]["bike"]


def test_downloads(url):
    status, headers, body = post(url + "/api/export.toml", {"params": {"c": "0.1"}})
    assert status == 200
    assert headers["content-disposition"] == 'attachment; filename="benchmark.toml"'
    assert b"c = 0.1\n" in body
    status, _, body = post(url + "/api/export.csv", {"model": "extended"})
    assert status == 200 and body.startswith(b"v,re1,im1")
    status, _, body = post(url + "/api/export.toml", {"params": {"mB": "-5"}})
    assert status == 422 and json.loads(body)["errors"]["mB"] == "mB = -5: must be > 0"


def test_serve_strict_is_the_rule_of_uploads(url):
    # the benchmark with a rear frame that is no rigid body (tests/test_explorer.py)
    from test_explorer import not_rigid_toml

    body = {"bike": {"filename": "frame.toml", "text": not_rigid_toml()}}
    refused = json.loads(post(url + "/api/bike", body)[2])
    assert not refused["ok"] and "bikestab serve --strict false" in refused["errors"]["bike"]
    with running_server(args=("--strict", "false")) as lenient:
        r = json.loads(post(lenient + "/api/bike", body)[2])
        assert r["ok"] and r["params"]["IByy"] == 30.0
        assert "not a rigid body's inertia" in lenient.output()  # the warning, on the server's log
