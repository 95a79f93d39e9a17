"""Grid checkpoints that cannot lie (issue 15, item 1): a chunk file copied from another
index, truncated, emptied, bit-flipped, written for another grid or unreadable is computed
again with one warning; a folder of another specification (with or without its manifest,
or of another package version) is refused with one error naming the differing field."""

from __future__ import annotations

import json
import shutil
import warnings

import numpy as np
import pytest

import bikestab
from bikestab import Bicycle
from bikestab.studies.grid import CheckpointWarning, grid

AXES = {"c": np.linspace(0.02, 0.12, 5), "lam": np.deg2rad([14.0, 18.0, 22.0, 26.0])}
CHUNK = 4  # 20 points: chunks 0-4


def run(ck=None, axes=AXES, **kw):
    return grid(Bicycle.benchmark(), axes, chunk_size=CHUNK, checkpoint=ck, progress=False, as_frame=True, **kw)


@pytest.fixture(scope="module")
def fresh():
    return run()


@pytest.fixture
def ck(tmp_path):
    d = tmp_path / "ck"
    run(d)
    return d


def chunk(d, i):
    return d / f"chunk_{i:06d}.npz"


def resume_warns(d, fresh, *needles):
    with pytest.warns(CheckpointWarning) as rec:
        out = run(d)
    assert out.equals(fresh)
    messages = [str(w.message) for w in rec]
    assert len(messages) == 1, messages
    for needle in needles:
        assert needle in messages[0], messages[0]
    return messages[0]


def test_clean_resume_reads_every_chunk_without_warning(ck, fresh, monkeypatch):
    import bikestab.studies.grid as g

    monkeypatch.setattr(g, "evaluate_chunk", lambda *a, **k: pytest.fail("a verified chunk was recomputed"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert run(ck).equals(fresh)


def test_chunk_copied_over_another_index_is_recomputed(ck, fresh):
    shutil.copyfile(chunk(ck, 2), chunk(ck, 3))
    msg = resume_warns(ck, fresh, "chunk_000003.npz", "not 3")
    assert "computing it again" in msg
    with warnings.catch_warnings():  # rewritten: the next resume is clean
        warnings.simplefilter("error")
        assert run(ck).equals(fresh)


@pytest.mark.parametrize(
    ("damage", "why"),
    [
        (lambda b: b[: len(b) // 2], "unreadable"),
        (lambda b: b"", "unreadable"),
        (lambda b: b"not a zip file at all", "unreadable"),
    ],
    ids=["truncated", "empty", "garbage"],
)
def test_truncated_empty_or_garbage_chunk_is_recomputed(ck, fresh, damage, why):
    p = chunk(ck, 1)
    p.write_bytes(damage(p.read_bytes()))
    resume_warns(ck, fresh, "chunk_000001.npz", why)


def test_bit_flip_in_the_results_is_recomputed(ck, fresh):
    """Flip one bit of one stored float (np.savez stores uncompressed, so the zip's own CRC
    may or may not catch it: either way the chunk is recomputed, never reused)."""
    import io
    import zipfile

    p = chunk(ck, 0)
    with np.load(p) as z:
        data = {k: z[k] for k in z.files}
    data["weave_speed"] = data["weave_speed"].copy()
    data["weave_speed"].view(np.uint64)[0] ^= np.uint64(1)
    buf = io.BytesIO()
    np.savez(buf, **data)  # a valid zip whose content no longer matches its checksum
    p.write_bytes(buf.getvalue())
    resume_warns(ck, fresh, "chunk_000000.npz", "checksum")
    raw = bytearray(chunk(ck, 0).read_bytes())  # and a raw flip inside the file
    with zipfile.ZipFile(p) as zf:
        info = zf.getinfo("weave_speed.npy")
    h = info.header_offset
    name_len, extra_len = int.from_bytes(raw[h + 26 : h + 28], "little"), int.from_bytes(raw[h + 28 : h + 30], "little")
    raw[h + 30 + name_len + extra_len + info.file_size - 5] ^= 0x01  # inside the last float
    p.write_bytes(bytes(raw))
    resume_warns(ck, fresh, "chunk_000000.npz")


def test_chunk_of_another_grid_is_recomputed(ck, fresh, tmp_path):
    other = tmp_path / "other"
    run(other, axes={"c": np.linspace(0.03, 0.13, 5), "lam": AXES["lam"]})
    shutil.copyfile(chunk(other, 4), chunk(ck, 4))
    resume_warns(ck, fresh, "chunk_000004.npz", "another grid")


def test_chunk_without_records_is_recomputed(ck, fresh):
    p = chunk(ck, 2)
    with np.load(p) as z:
        data = {k: z[k] for k in z.files if not k.startswith("_")}
    np.savez(p, **data)  # the results alone, as an old bikestab wrote them
    resume_warns(ck, fresh, "chunk_000002.npz", "no _digest")


def test_manifest_of_another_spec_is_refused_naming_the_field(ck):
    with pytest.raises(ValueError, match=r"belongs to another grid: model = 'whipple' there, 'rigid' here"):
        run(ck, model="rigid")
    with pytest.raises(ValueError, match=r"belongs to another grid: chunk_size = 4 there, 3 here"):
        grid(Bicycle.benchmark(), AXES, chunk_size=3, checkpoint=ck, progress=False)
    with pytest.raises(ValueError, match=r"params.c = \[0.02, .* there, \[0.03, .* here") as e:
        run(ck, axes={"c": np.linspace(0.03, 0.13, 5), "lam": AXES["lam"]})
    assert str(ck) in str(e.value)


def test_no_manifest_and_chunks_of_another_spec_is_refused(ck, fresh):
    (ck / "manifest.json").unlink()
    other = {"c": np.linspace(0.03, 0.13, 5), "lam": AXES["lam"]}
    with pytest.raises(ValueError, match=r"ck belongs to another grid: chunk_000000.npz: params.c = "):
        run(ck, axes=other)
    assert not (ck / "manifest.json").exists()
    with warnings.catch_warnings():  # the same spec: its own chunks are reused
        warnings.simplefilter("error")
        assert run(ck).equals(fresh)
    assert json.loads((ck / "manifest.json").read_text())["spec"]["chunk_size"] == CHUNK


def test_another_package_version_is_refused(ck, monkeypatch):
    monkeypatch.setattr(bikestab, "__version__", "0.0.0+other")
    with pytest.raises(ValueError, match=r"version = '.*' there, '0.0.0\+other' here"):
        run(ck)


def test_manifest_records_the_full_spec(ck):
    m = json.loads((ck / "manifest.json").read_text())
    assert m["format"] == 2 and len(m["digest"]) == 64 and m["n_chunks"] == 5
    spec = m["spec"]
    assert spec["version"] == bikestab.__version__
    assert {"model", "bike", "front_tyre", "rear_tyre", "compliance", "c_delta", "axes", "v_min", "v_max", "rtol",
            "chunk_size"} <= set(spec)  # fmt: skip
    with np.load(chunk(ck, 3)) as z:
        assert int(z["_index"]) == 3 and str(z["_digest"]) == m["digest"] and len(str(z["_sha256"])) == 64


def test_unreadable_manifest_is_one_clear_error(ck):
    (ck / "manifest.json").write_text("{not json")
    with pytest.raises(ValueError, match="manifest.json is unreadable"):
        run(ck)


def test_checkpoint_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ValueError, match="not a directory"):
        run(f)


def test_cli_resume_of_a_copied_chunk_is_one_warning_line(tmp_path, capsys):
    from bikestab.cli import main

    spec = tmp_path / "g.toml"
    spec.write_text('bike = "benchmark"\nchunk_size = 3\n[params]\nc = { start = 0.02, stop = 0.12, num = 12 }\n')
    ck, a, b = tmp_path / "ck", tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(["study", "grid", str(spec), "--checkpoint", str(ck), "--out", str(a)]) == 0
    shutil.copyfile(chunk(ck, 2), chunk(ck, 3))
    capsys.readouterr()
    assert main(["study", "grid", str(spec), "--checkpoint", str(ck), "--out", str(b)]) == 0
    warned = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert warned == [f"bikestab: warning: checkpoint {ck}: chunk_000003.npz: it is chunk 2, not 3; computing it again"]
    assert a.read_text() == b.read_text()
