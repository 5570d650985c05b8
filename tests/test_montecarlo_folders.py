"""The Monte Carlo output folder: checksummed chunks, a damaged chunk or manifest,
stray files, the folder lock, a failed write (a full disk), a case with nothing
to vary, and the shipped example case."""

from __future__ import annotations

import errno
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

import sdps
from sdps import cli
from sdps.montecarlo import ChunkStore
from _cases import SPHERE  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SDPS = [sys.executable, "-m", "sdps"]


MC = """
[montecarlo]
samples = 300
seed = 5
chunk_size = 50
[[montecarlo.vary]]
key = "aerodynamics.cd"
dist = "normal"
relative_sd = 0.1
[[montecarlo.vary]]
key = "environment.wind.from_deg"
dist = "uniform_direction"
"""


def run_cli(args, **kw):
    return subprocess.run(SDPS + [str(a) for a in args], capture_output=True, text=True, **kw)


def no_traceback(r):
    assert "Traceback" not in r.stderr, r.stderr
    return r


@pytest.fixture()
def case(tmp_path):
    path = tmp_path / "sphere.toml"
    path.write_text(SPHERE + MC)
    return path


@pytest.fixture()
def reference(case, tmp_path):
    """An uninterrupted run in OUT/full: its folder and its table."""
    out = tmp_path / "full"
    r = run_cli(["montecarlo", case, "-o", out, "--no-progress"])
    assert r.returncode == 0, r.stderr
    return out, pd.read_parquet(out / "flights.parquet")


def partial_copy(full: Path, dest: Path) -> Path:
    """The folder of a run whose final outputs are not written yet."""
    (dest / "chunks").mkdir(parents=True)
    (dest / "manifest.json").write_bytes((full / "manifest.json").read_bytes())
    for p in (full / "chunks").iterdir():
        (dest / "chunks" / p.name).write_bytes(p.read_bytes())
    return dest


def test_the_manifest_records_each_chunks_size_and_sha256(reference):
    out, _ = reference
    manifest = json.loads((out / "manifest.json").read_text())
    chunks = sorted((out / "chunks").glob("*.parquet"))
    assert [p.name for p in chunks] == [f"chunk-{i:06d}.parquet" for i in range(6)]
    assert sorted(manifest["chunks"]) == [p.name for p in chunks]
    for p in chunks:
        data = p.read_bytes()
        assert manifest["chunks"][p.name] == {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def test_damaged_chunks_are_reported_and_run_again_to_the_same_table(case, reference, tmp_path):
    full, table = reference
    part = partial_copy(full, tmp_path / "part")
    chunks = part / "chunks"
    (chunks / "chunk-000001.parquet").write_bytes(b"")                                  # empty
    data = (chunks / "chunk-000002.parquet").read_bytes()
    (chunks / "chunk-000002.parquet").write_bytes(data[: len(data) // 2])               # truncated
    data = bytearray((chunks / "chunk-000004.parquet").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (chunks / "chunk-000004.parquet").write_bytes(bytes(data))                          # same size, other bytes
    kept = (chunks / "chunk-000000.parquet").stat().st_mtime_ns
    r = no_traceback(run_cli(["montecarlo", case, "-o", part, "--resume", "--no-progress"]))
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stderr.splitlines() if "damaged" in line]
    assert len(lines) == 3
    for name, line in zip(("chunk-000001", "chunk-000002", "chunk-000004"), lines):
        assert f"{name}.parquet" in line and "running its samples again" in line
    assert "0 bytes" in lines[0] and "sha256" in lines[2]
    assert (chunks / "chunk-000000.parquet").stat().st_mtime_ns == kept
    pd.testing.assert_frame_equal(pd.read_parquet(part / "flights.parquet"), table, check_exact=True)
    # The chunks run again are recorded afresh: a second resume keeps them all.
    r = run_cli(["montecarlo", case, "-o", part, "--resume", "--no-progress"])
    assert r.returncode == 0 and "damaged" not in r.stderr, r.stderr


def test_unrecorded_and_stray_files_in_the_chunks_folder(case, reference, tmp_path):
    full, table = reference
    part = partial_copy(full, tmp_path / "part")
    chunks = part / "chunks"
    manifest = json.loads((part / "manifest.json").read_text())
    del manifest["chunks"]["chunk-000003.parquet"]       # a chunk the manifest does not know
    (part / "manifest.json").write_text(json.dumps(manifest))
    (chunks / "chunk-000005.parquet").unlink()           # a recorded chunk that is missing
    (chunks / "notes.txt").write_text("mine")
    (chunks / "chunk-abc.parquet").write_bytes(b"x")
    (chunks / "chunk-000099.parquet").write_bytes(b"x")  # beyond the run's 6 chunks
    (chunks / "chunk-000002.tmp").write_bytes(b"partial")
    r = no_traceback(run_cli(["montecarlo", case, "-o", part, "--resume", "--no-progress"]))
    assert r.returncode == 0, r.stderr
    stray = [line for line in r.stderr.splitlines() if "ignoring" in line]
    assert len(stray) == 1 and "3 file(s)" in stray[0] and "notes.txt" in stray[0], r.stderr
    assert "chunk-000003.parquet" in r.stderr and "not recorded" in r.stderr
    assert (chunks / "notes.txt").read_text() == "mine" and (chunks / "chunk-000099.parquet").exists()
    assert not (chunks / "chunk-000002.tmp").exists()
    pd.testing.assert_frame_equal(pd.read_parquet(part / "flights.parquet"), table, check_exact=True)


@pytest.mark.parametrize("text", ["", "{\"digest\": ", "[1, 2]", "{\"samples\": 300}",
                                  "{\"digest\": \"x\", \"samples\": 300, \"chunk_size\": 50, \"chunks\": [1]}"])
def test_a_damaged_manifest_is_one_line_and_exit_2(case, reference, tmp_path, text):
    full, table = reference
    part = partial_copy(full, tmp_path / "part")
    (part / "manifest.json").write_text(text)
    for extra in (["--resume"], []):
        r = no_traceback(run_cli(["montecarlo", case, "-o", part, "--no-progress"] + extra))
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "manifest.json is damaged" in lines[0], r.stderr
        assert f"remove the folder {part}" in lines[0] and "--overwrite" in lines[0]
    r = run_cli(["montecarlo", case, "-o", part, "--overwrite", "--no-progress"])
    assert r.returncode == 0, r.stderr
    pd.testing.assert_frame_equal(pd.read_parquet(part / "flights.parquet"), table, check_exact=True)


def wait_for_chunks(folder: Path, n: int, proc) -> None:
    deadline = time.time() + 60
    while time.time() < deadline and len(list((folder / "chunks").glob("*.parquet"))) < n:
        assert proc.poll() is None, "the run ended early"
        time.sleep(0.01)


def test_a_second_run_in_a_folder_in_use_is_refused_and_a_killed_run_leaves_no_lock(case, tmp_path):
    out = tmp_path / "busy"
    args = ["montecarlo", str(case), "-n", "3000", "--chunk-size", "50", "--threads", "1", "-o", str(out),
            "--no-progress"]
    # The same run, slowed down (0.2 s after each chunk) so that it is still running below.
    slow = (f"import sdps, time; sdps.monte_carlo({str(case)!r}, samples=3000, chunk_size=50, threads=1, "
            f"output={str(out)!r}, progress=lambda n, total: time.sleep(0.2))")
    proc = subprocess.Popen([sys.executable, "-c", slow], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_chunks(out, 2, proc)
        for extra in (["--resume"], ["--overwrite"], []):
            r = no_traceback(run_cli(args + extra))
            assert r.returncode == 2, r.stderr
            lines = r.stderr.strip().splitlines()
            assert len(lines) == 1 and str(out) in lines[0] and str(out / ".sdps.lock") in lines[0], r.stderr
            assert "in use by another sdps run" in lines[0]
        assert proc.poll() is None and (out / "chunks").is_dir()
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert (out / ".sdps.lock").exists()
    r = run_cli(args + ["--resume"])
    assert r.returncode == 0, r.stderr
    assert len(pd.read_parquet(out / "flights.parquet")) == 3000


def test_the_lock_is_held_by_the_python_api_too(case, tmp_path):
    fcntl = pytest.importorskip("fcntl")
    out = tmp_path / "api"
    out.mkdir()
    fd = os.open(out / ".sdps.lock", os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(sdps.InputError, match="in use by another sdps run"):
            sdps.monte_carlo(case, samples=20, output=out)
    finally:
        os.close(fd)
    result = sdps.monte_carlo(case, samples=20, output=out)
    assert len(result.table) == 20
    # Released at the end: the same process can lock the folder again.
    fd = os.open(out / ".sdps.lock", os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    finally:
        os.close(fd)


@pytest.mark.parametrize("fail_at", [3, 8], ids=["a chunk", "flights.csv"])
def test_a_full_disk_exits_3_and_resume_finishes_the_run(case, reference, tmp_path, monkeypatch, capsys,
                                                         fail_at):
    _, table = reference
    out = tmp_path / "full-disk"
    real = ChunkStore._write_file
    calls = []

    def write_file(path, data):
        calls.append(Path(path).name)
        if len(calls) == fail_at:
            with open(path, "wb") as f:
                f.write(data[: len(data) // 3])       # a partial write, then the disk is full
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        real(path, data)

    monkeypatch.setattr(ChunkStore, "_write_file", staticmethod(write_file))
    args = ["montecarlo", str(case), "--seed", "5", "-o", str(out), "--no-progress"]
    assert cli.main(args) == 3
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "no space left on the device" in lines[0]
    assert f"`sdps montecarlo {case} --seed 5 -o {out} --resume` will finish the run" in lines[0]
    assert "nothing already written is lost" in lines[0]
    failed = calls[-1].removesuffix(".tmp")
    assert failed in lines[0]
    # What was written is whole and recorded; no partial file is left.
    manifest = json.loads((out / "manifest.json").read_text())
    written = sorted(p.name for p in (out / "chunks").iterdir())
    assert written == sorted(manifest["chunks"]) and len(written) == min(fail_at - 1, 6)
    assert not list(out.rglob("*.tmp"))
    monkeypatch.setattr(ChunkStore, "_write_file", staticmethod(real))
    assert cli.main(args + ["--resume"]) == 0
    assert "damaged" not in capsys.readouterr().err
    pd.testing.assert_frame_equal(pd.read_parquet(out / "flights.parquet"), table, check_exact=True)
    assert len(pd.read_csv(out / "flights.csv")) == 300


def test_an_oserror_writing_the_manifest_exits_3(case, tmp_path, monkeypatch, capsys):
    out = tmp_path / "eio"
    real = os.replace

    def replace(src, dst):
        if Path(dst).name == "manifest.json" and (Path(src).parent / "chunks").exists() and \
                any((Path(src).parent / "chunks").iterdir()):
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    assert cli.main(["montecarlo", str(case), "-o", str(out), "--no-progress"]) == 3
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "manifest.json" in err and "--resume" in err, err
    monkeypatch.setattr(os, "replace", real)
    assert cli.main(["montecarlo", str(case), "-o", str(out), "--no-progress", "--resume"]) == 0


def test_the_exit_codes_are_in_the_help():
    r = run_cli(["--help"])
    assert r.returncode == 0
    assert "exit codes:" in r.stdout and "3 " in r.stdout and "--resume" in r.stdout


@pytest.mark.parametrize("section", ["", "\n[montecarlo]\nsamples = 10\nseed = 3\n"],
                         ids=["no section", "nothing varied"])
def test_a_case_with_nothing_to_vary_is_refused(tmp_path, section):
    path = tmp_path / "plain.toml"
    path.write_text(SPHERE + section)
    r = no_traceback(run_cli(["montecarlo", path, "-n", "5", "-o", tmp_path / "out"]))
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "nothing to vary" in lines[0] and "[[montecarlo.vary]]" in lines[0], r.stderr
    assert str(path) in lines[0]
    assert not (tmp_path / "out").exists()
    with pytest.raises(sdps.InputError, match="nothing to vary"):
        sdps.monte_carlo(path, samples=5)


def test_a_case_with_only_failures_is_a_monte_carlo(tmp_path):
    path = tmp_path / "chute.toml"
    path.write_text(SPHERE + '[[recovery.parachutes]]\nname = "main"\ncds_m2 = 1.0\ntrigger = "apogee"\n'
                    '[montecarlo]\nsamples = 20\nseed = 2\n[[montecarlo.fail]]\n'
                    'what = "recovery.parachutes.main"\nprobability = 0.5\n')
    r = run_cli(["montecarlo", path, "-o", tmp_path / "out", "--no-progress"])
    assert r.returncode == 0, r.stderr
    table = pd.read_parquet(tmp_path / "out" / "flights.parquet")
    assert table["fail.recovery.parachutes.main"].any() and not table["fail.recovery.parachutes.main"].all()


def test_the_example_montecarlo_case_runs(tmp_path):
    example = EXAMPLES / "validation-vehicle-montecarlo.toml"
    r = run_cli(["montecarlo", example, "-n", "12", "--chunk-size", "5", "-o", tmp_path / "ex", "--no-progress"])
    assert r.returncode == 0, r.stderr
    table = pd.read_parquet(tmp_path / "ex" / "flights.parquet")
    assert len(table) == 12 and (table["status"] == "ok").all()
    varied = ["aerodynamics.scale.cd", "motor.thrust_n", "launch.rail.elevation_deg", "launch.rail.azimuth_deg",
              "vehicle.components.payload.mass_kg", "environment.wind.from_deg"]
    assert all(table[k].nunique() == 12 for k in varied)
    assert table["launch.rail.elevation_deg"].max() <= 90.0
    assert table["impact_distance_m"].nunique() == 12
    summary = json.loads((tmp_path / "ex" / "summary.json").read_text())
    assert summary["samples"] == 12 and summary["landing"]["count"] == 12
    # The nominal flight of the example is the ballistic validation vehicle's in a wind.
    flight = sdps.simulate(example)
    assert flight.summary["apogee_agl_m"] > 10_000


def test_a_failed_write_in_a_sweep_names_the_sweep_to_resume(case, tmp_path, monkeypatch, capsys):
    def write_file(path, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(ChunkStore, "_write_file", staticmethod(write_file))
    out = tmp_path / "sw"
    args = ["sweep", str(case), "--set", "aerodynamics.cd=0.3,0.6", "-o", str(out), "--no-progress"]
    assert cli.main(args) == 3
    err = capsys.readouterr().err
    assert f"`sdps sweep {case} --set aerodynamics.cd=0.3,0.6 -o {out} --resume`" in err, err
    # In Python: an OutputWriteError (an SdpsError) with the folder and the errno.
    with pytest.raises(sdps.SdpsError, match="resume=True") as info:
        sdps.monte_carlo(case, samples=10, output=tmp_path / "api")
    assert info.value.errno == errno.ENOSPC and info.value.output == tmp_path / "api"
