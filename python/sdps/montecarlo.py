"""Monte Carlo dispersion and deterministic sweeps.

>>> import sdps
>>> result = sdps.monte_carlo("examples/validation-vehicle.toml", samples=500, seed=1)   # doctest: +SKIP
>>> table, summary = result                                                           # doctest: +SKIP
>>> summary["outcomes"]["apogee_agl_m"]["sd"]                                          # doctest: +SKIP

The per-sample work is in Rust (``sdps._core.Plan``): sample ``i`` is a pure
function of (seed, i), so the table is the same whatever runs it: one thread,
many, or a Dask cluster. This module cuts the samples into chunks, runs them
(locally on a thread pool inside Rust, or as Dask tasks), writes each finished
chunk to ``OUT/chunks/`` at once (atomically), and resumes an interrupted run
from the chunks already there. The statistics and landing ellipses are in
:mod:`sdps.dispersion`.
"""

from __future__ import annotations

import errno as _errno
import hashlib
import io
import json
import os
import re
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from sdps import _core
from sdps.dispersion import summarize
from sdps.errors import InputError, SdpsError
from sdps.flight import CaseLike, load_case

__all__ = ["monte_carlo", "sweep", "MonteCarloResult", "run_chunk", "parse_set", "OutputWriteError",
           "FolderLockedError"]

MANIFEST = "manifest.json"
LOCK = ".sdps.lock"
DEFAULT_CHUNK = 50
_OWN_FILES = (MANIFEST, "flights.parquet", "flights.csv", "summary.json")
_CHUNK_NAME = re.compile(r"chunk-(\d{6})\.parquet")


class OutputWriteError(SdpsError):
    """Writing the results of a run failed (a full disk, a lost mount, no
    permission): the chunks already written are kept, and a resumed run in the
    same folder finishes it. ``output`` is the run's folder, ``errno`` the error
    number of the failed write (``errno.ENOSPC`` for a full disk)."""

    def __init__(self, message: str, *, output: Path, path: str | None = None, errno: int | None = None,
                 command: str | None = None) -> None:
        super().__init__(message, path=path)
        self.output = Path(output)
        self.errno = errno
        self.command = command

    def __str__(self) -> str:
        command = self.command or f"the same run with output={str(self.output)!r}, resume=True"
        return f"{self.args[0]}; nothing already written is lost: {command} will finish the run"


class FolderLockedError(InputError):
    """Another run holds the lock of the output folder."""


def _note(message: str) -> None:
    print(f"sdps: {message}", file=sys.stderr, flush=True)


@dataclass
class MonteCarloResult:
    """The per-flight table (one row per sample, in sample order) and the summary
    statistics. Unpacks as ``table, summary = result``."""

    table: pd.DataFrame
    summary: dict
    output: Path | None = None
    files: list = field(default_factory=list)

    def __iter__(self):
        return iter((self.table, self.summary))

    def plot_dispersion(self, label: str = "", compare=None, **kwargs):
        """The impact points with their 50/95/99.7 % ellipses over the map of the
        launch site (the paper's Fig. 7); `compare` overlays other results as
        (label, result) pairs. Returns the matplotlib figure."""
        from sdps import dispersion_plots

        others = [(name, r.table, r.summary) for name, r in (compare or [])]
        # A staged vehicle's dropped stages land on the same map.
        others += dispersion_plots.body_runs(self.table, self.summary)
        return dispersion_plots.plot_dispersion(self.table, self.summary, label=label or self.summary.get("case", ""),
                                                compare=others or None, **kwargs)

    def _repr_html_(self) -> str:
        """Jupyter's rich display: the statistics as a table (sdps.report.notebook)."""
        from sdps.report.notebook import monte_carlo_html_summary

        return monte_carlo_html_summary(self)

    def report(self, path, nominal=None, case_toml: str | None = None) -> Path:
        """Writes the interactive HTML page (sdps.report.html); ``nominal``: the nominal Flight."""
        from sdps.report import html

        write = html.sweep_report if "sets" in self.summary else html.monte_carlo_report
        return write(self.table, self.summary, path, nominal=nominal, case_toml=case_toml)

    def save_plots(self, outdir, formats=("png", "svg"), dpi: int = 100):
        """Writes the Monte Carlo figures (histograms of apogee and landing distance,
        the dispersion map); returns the paths."""
        from sdps import dispersion_plots

        return dispersion_plots.save_monte_carlo_plots(self.table, self.summary, outdir, formats=formats, dpi=dpi)


def _launch_site(case: "_core.Case") -> dict:
    """The pad of a case, for maps of its dispersion."""
    launch = json.loads(case.to_json())["launch"]
    return {"latitude_deg": launch["latitude_deg"], "longitude_deg": launch["longitude_deg"],
            "elevation_m": launch.get("elevation_m", 0.0)}


# --- plans and chunks -------------------------------------------------------

def _spec(case: "_core.Case", kind: str, **extra) -> dict:
    """A picklable, hashable description of a plan: rebuilt identically anywhere."""
    return {"kind": kind, "case": case.to_json(), "base_dir": case.base_dir, **extra}


def _digest(spec: Mapping[str, Any]) -> str:
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()


_PLANS: dict[str, "_core.Plan"] = {}


def _plan(spec: Mapping[str, Any]) -> "_core.Plan":
    """The plan of a spec, cached per process (a cluster worker builds it once)."""
    key = _digest(spec)
    plan = _PLANS.get(key)
    if plan is None:
        case = _core.load_case_json(spec["case"], spec["base_dir"])
        if spec["kind"] == "sweep":
            plan = _core.sweep_plan(case, json.dumps(spec["sets"]))
        else:
            plan = _core.monte_carlo_plan(case, spec["samples"], spec["seed"])
        _PLANS.clear()
        _PLANS[key] = plan
    return plan


def run_chunk(spec: Mapping[str, Any], indices: Sequence[int], threads: int = 0) -> pd.DataFrame:
    """Flies the samples ``indices`` of a plan; the table rows of those samples.

    This is the one function every backend calls (a local thread pool or a Dask
    task), so their tables are identical."""
    names, cols = _plan(spec).run([int(i) for i in indices], int(threads))
    return pd.DataFrame({n: cols[n] for n in names})


def _chunks(samples: int, size: int) -> list[range]:
    return [range(s, min(s + size, samples)) for s in range(0, samples, size)]


class _FolderLock:
    """An exclusive OS lock on ``OUT/.sdps.lock`` (flock on POSIX, a byte-range
    lock on Windows): held while a run uses the folder, released when the run
    ends or its process dies, so a killed run leaves no stale lock."""

    def __init__(self, outdir: Path):
        self.path = outdir / LOCK
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        self.fd: int | None = fd
        try:
            self._acquire(fd)
        except BlockingIOError:
            os.close(fd)
            self.fd = None
            raise FolderLockedError(
                f"{outdir} is in use by another sdps run (it holds the lock {self.path}): wait for that run to "
                f"finish, or use another output folder", path=str(self.path)) from None

    @staticmethod
    def _acquire(fd: int) -> None:
        if sys.platform == "win32":  # pragma: no cover - Windows
            import msvcrt

            try:
                msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
            except OSError as exc:
                raise BlockingIOError(str(exc)) from exc
        else:
            import fcntl

            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)

    def release(self) -> None:
        if self.fd is not None:
            os.close(self.fd)  # closing the descriptor releases the lock
            self.fd = None


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


class ChunkStore:
    """Finished chunks in ``OUT/chunks/chunk-NNNNNN.parquet`` with a manifest.

    Each chunk is written to a temporary name, its size and sha256 are recorded
    in ``manifest.json`` (itself replaced atomically), and only then is the chunk
    renamed to its final name: a killed process leaves only whole chunks, each
    with its checksum. ``resume`` keeps the chunks whose size and checksum match,
    and runs again those that are damaged or not recorded. The folder is locked
    while the store is open (:meth:`close` releases it)."""

    def __init__(self, outdir: Path, spec: dict, samples: int, chunk_size: int,
                 resume: bool, overwrite: bool):
        self.outdir = Path(outdir)
        self.dir = self.outdir / "chunks"
        self.n_chunks = len(_chunks(samples, chunk_size))
        self.outdir.mkdir(parents=True, exist_ok=True)
        self.lock = _FolderLock(self.outdir)
        try:
            self._open(spec, samples, chunk_size, resume, overwrite)
        except BaseException:
            self.lock.release()
            raise

    def _open(self, spec: dict, samples: int, chunk_size: int, resume: bool, overwrite: bool) -> None:
        self.manifest: dict = {"digest": _digest(spec), "kind": spec["kind"], "samples": samples,
                               "chunk_size": chunk_size, "sdps": _core.__version__, "chunks": {}}
        path = self.outdir / MANIFEST
        if path.exists() and not overwrite:
            old = self._read_manifest(path)
            if not resume:
                raise InputError(
                    f"{self.outdir} already holds a run: pass --resume to complete it, "
                    f"or --overwrite to start again")
            same = {k: old.get(k) for k in ("digest", "samples", "chunk_size")} == \
                   {k: self.manifest[k] for k in ("digest", "samples", "chunk_size")}
            if not same:
                raise InputError(
                    f"{self.outdir} holds a different run (another case, seed, sample count or "
                    f"chunk size); use another output folder or --overwrite")
            self.manifest["chunks"] = dict(old.get("chunks") or {})
        elif overwrite:
            shutil.rmtree(self.dir, ignore_errors=True)
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
            # Left by a killed run (this run holds the lock, so no other is writing them).
            for tmp in [*self.dir.glob("*.tmp"), *(self.outdir / f"{n}.tmp" for n in _OWN_FILES)]:
                tmp.unlink(missing_ok=True)
        except OSError as exc:
            raise self._write_error(exc, self.dir) from exc
        self._done = self._verify()
        self._save_manifest()

    def _read_manifest(self, path: Path) -> dict:
        """The manifest of the run in the folder; a damaged one is an InputError
        that says what to do (it cannot be rebuilt: it names the run the chunks
        belong to)."""
        try:
            old = json.loads(path.read_text())
            problem = None
            if not isinstance(old, dict):
                problem = "not a JSON object"
            elif not all(k in old for k in ("digest", "samples", "chunk_size")):
                problem = "it lacks the run's digest, sample count or chunk size"
            elif not isinstance(old.get("chunks", {}), dict) or not all(
                    isinstance(v, dict) and isinstance(v.get("bytes"), int) and isinstance(v.get("sha256"), str)
                    for v in old.get("chunks", {}).values()):
                problem = "its list of chunks is malformed"
        except (ValueError, UnicodeDecodeError) as exc:
            problem = f"not valid JSON ({exc})"
        if problem is not None:
            raise InputError(
                f"{path} is damaged ({problem}), so the chunks in {self.dir} cannot be checked: remove the folder "
                f"{self.outdir} (or pass --overwrite) to start the run again", path=str(path))
        return old

    def _verify(self) -> set[int]:
        """The chunks on disk whose size and checksum match the manifest. Damaged
        and unrecorded chunks are removed (with a note) and will be run again;
        files that are no chunk of this run are left alone (with a note)."""
        done: set[int] = set()
        recorded = self.manifest["chunks"]
        stray, unrecorded = [], []
        for p in sorted(self.dir.iterdir()):
            m = _CHUNK_NAME.fullmatch(p.name)
            if not m or int(m.group(1)) >= self.n_chunks or not p.is_file():
                stray.append(p.name)
                continue
            entry = recorded.get(p.name)
            if entry is None:
                unrecorded.append(p)
                continue
            why: str | None
            try:
                data = p.read_bytes()
            except OSError as exc:
                data, why = None, f"cannot be read: {exc.strerror or exc}"
            if data is not None:
                why = (f"{len(data)} bytes, the manifest says {entry['bytes']}" if len(data) != entry["bytes"]
                       else "its sha256 differs from the manifest's" if _sha256(data) != entry["sha256"] else None)
            if why is None:
                done.add(int(m.group(1)))
                continue
            _note(f"warning: {p} is damaged ({why}); running its samples again")
            del recorded[p.name]
            self._discard(p)
        if unrecorded:
            names = ", ".join(p.name for p in unrecorded[:3]) + (", ..." if len(unrecorded) > 3 else "")
            _note(f"warning: {len(unrecorded)} chunk file(s) in {self.dir} are not recorded in {MANIFEST} "
                  f"({names}); running their samples again")
            for p in unrecorded:
                self._discard(p)
        # Only the chunks kept stay recorded (a recorded chunk whose file is missing is run again).
        self.manifest["chunks"] = {n: e for n, e in recorded.items()
                                   if (m := _CHUNK_NAME.fullmatch(n)) and int(m.group(1)) in done}
        if stray:
            names = ", ".join(stray[:3]) + (", ..." if len(stray) > 3 else "")
            _note(f"note: ignoring {len(stray)} file(s) in {self.dir} that are no chunk of this run ({names})")
        return done

    def _discard(self, p: Path) -> None:
        try:
            p.unlink()
        except FileNotFoundError:
            pass
        except OSError as exc:
            raise self._write_error(exc, p) from exc

    def _write_error(self, exc: OSError, path: Path) -> OutputWriteError:
        what = exc.strerror or str(exc)
        if exc.errno == _errno.ENOSPC:
            what = "no space left on the device"
        return OutputWriteError(f"cannot write {path}: {what}", output=self.outdir, path=str(path),
                                errno=exc.errno)

    def _save_manifest(self) -> None:
        path = self.outdir / MANIFEST
        tmp = path.with_name(MANIFEST + ".tmp")
        text = json.dumps(self.manifest, indent=2) + "\n"
        try:
            with open(tmp, "w") as f:
                f.write(text)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except OSError as exc:
            _unlink_quietly(tmp)
            raise self._write_error(exc, path) from exc

    def name(self, chunk: int) -> Path:
        return self.dir / f"chunk-{chunk:06d}.parquet"

    def done(self) -> set[int]:
        return set(self._done)

    def write(self, chunk: int, table: pd.DataFrame) -> None:
        final = self.name(chunk)
        tmp = final.with_suffix(".tmp")
        buf = io.BytesIO()
        table.to_parquet(buf, index=False)
        data = buf.getvalue()
        try:
            self._write_file(tmp, data)
        except OSError as exc:
            _unlink_quietly(tmp)
            raise self._write_error(exc, final) from exc
        # Recorded before the rename: every chunk under its final name has its checksum.
        self.manifest["chunks"][final.name] = {"bytes": len(data), "sha256": _sha256(data)}
        try:
            self._save_manifest()
        except OutputWriteError:
            del self.manifest["chunks"][final.name]
            _unlink_quietly(tmp)
            raise
        try:
            os.replace(tmp, final)
        except OSError as exc:
            _unlink_quietly(tmp)
            raise self._write_error(exc, final) from exc
        self._done.add(chunk)

    @staticmethod
    def _write_file(path: Path, data: bytes) -> None:
        with open(path, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())

    def read_all(self, n_chunks: int) -> pd.DataFrame:
        return pd.concat([self._chunk_table(c) for c in range(n_chunks)], ignore_index=True)

    def _chunk_table(self, c: int) -> pd.DataFrame:
        """Chunk `c` read back, checked against its manifest entry."""
        p = self.name(c)
        entry = self.manifest["chunks"].get(p.name)
        data = p.read_bytes() if p.exists() else b""
        if entry is None or len(data) != entry["bytes"] or _sha256(data) != entry["sha256"]:
            raise OutputWriteError(f"{p} changed on disk during the run", output=self.outdir, path=str(p))
        return pd.read_parquet(io.BytesIO(data))

    def stream_outputs(self, n_chunks: int, make_summary: Callable[[pd.DataFrame], dict]) -> tuple[pd.DataFrame, dict, list[Path]]:
        """Writes flights.parquet and flights.csv one chunk at a time (the whole
        table is never held), then summary.json; returns the statistics table (the
        table without its text columns: what the summary reads), the summary and
        the paths. Memory: one chunk, plus 8 bytes per flight per numeric column."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        paths = [self.outdir / "flights.parquet", self.outdir / "flights.csv", self.outdir / "summary.json"]
        tmps = [p.with_name(p.name + ".tmp") for p in paths]
        kept: list[pd.DataFrame] = []
        writer = None
        try:
            with open(tmps[1], "w") as csv:
                for c in range(n_chunks):
                    chunk = self._chunk_table(c)
                    arrow = pa.Table.from_pandas(chunk, preserve_index=False)
                    if writer is None:
                        writer = pq.ParquetWriter(tmps[0], arrow.schema)
                    writer.write_table(arrow)
                    csv.write(chunk.to_csv(index=False, header=(c == 0)))
                    kept.append(chunk.drop(columns=["reason"]).astype({"status": "category"}))
                csv.flush()
                os.fsync(csv.fileno())
            if writer is not None:
                writer.close()
                writer = None
            table = pd.concat(kept, ignore_index=True)
            table["status"] = table["status"].astype(str)
            summary = make_summary(table)
            self._write_file(tmps[2], (json.dumps(summary, indent=2, allow_nan=False, default=_json_default)
                                       + "\n").encode())
            for tmp, path in zip(tmps, paths):
                os.replace(tmp, path)
        except OSError as exc:
            if writer is not None:
                writer.close()
            for tmp in tmps:
                _unlink_quietly(tmp)
            raise self._write_error(exc, self.outdir) from exc
        return table, summary, paths

    def write_outputs(self, table: pd.DataFrame, summary: dict) -> list[Path]:
        paths = [self.outdir / "flights.parquet", self.outdir / "flights.csv", self.outdir / "summary.json"]
        texts = [None, table.to_csv(index=False),
                 json.dumps(summary, indent=2, allow_nan=False, default=_json_default) + "\n"]
        buf = io.BytesIO()
        table.to_parquet(buf, index=False)
        for path, text in zip(paths, texts):
            data = buf.getvalue() if text is None else text.encode()
            tmp = path.with_name(path.name + ".tmp")
            try:
                self._write_file(tmp, data)
                os.replace(tmp, path)
            except OSError as exc:
                _unlink_quietly(tmp)
                raise self._write_error(exc, path) from exc
        return paths

    def close(self) -> None:
        self.lock.release()


def _unlink_quietly(path: Path) -> None:
    try:
        path.unlink()
    except OSError:
        pass


# --- backends ---------------------------------------------------------------

def _run_local(spec, todo, threads, on_done):
    for chunk, indices in todo:
        on_done(chunk, run_chunk(spec, list(indices), threads))


def _dask_client(scheduler: str, workers: int | None):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise _core.InputError(
            "--scheduler needs dask.distributed: pip install 'sdps[dask]'") from exc
    if scheduler == "local":
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=True, dashboard_address=None, host="127.0.0.1")
        return Client(cluster), cluster
    try:
        return Client(scheduler, timeout="20s"), None
    except (OSError, TimeoutError) as exc:
        raise _core.InputError(f"--scheduler {scheduler}: cannot reach the Dask scheduler: {exc}") from exc


def _run_dask(spec, todo, scheduler, workers, on_done):
    from dask.distributed import as_completed

    client, cluster = _dask_client(scheduler, workers)
    try:
        futures = {}
        for chunk, indices in todo:
            f = client.submit(run_chunk, spec, list(indices), 1, key=f"sdps-chunk-{_digest(spec)[:12]}-{chunk}",
                              pure=False)
            futures[f] = chunk
        for f in as_completed(futures):
            on_done(futures[f], f.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _execute(spec: dict, samples: int, chunk_size: int, output, resume: bool, overwrite: bool,
             threads: int, scheduler: str | None, workers: int | None,
             progress: bool | Callable[[int, int], None] | None,
             make_summary: Callable[[pd.DataFrame], dict],
             keep_table: bool = True) -> tuple[pd.DataFrame, dict, Path | None, list[Path]]:
    """Runs the chunks not yet done, then summarises the table and, with an
    output folder, writes the results; the folder stays locked throughout.
    Without ``keep_table`` (an output folder only) the files are written chunk
    by chunk and the returned table lacks its text column ``reason``."""
    chunks = _chunks(samples, chunk_size)
    store = ChunkStore(Path(output), spec, samples, chunk_size, resume, overwrite) if output else None
    try:
        results: dict[int, pd.DataFrame] = {}
        finished = store.done() if store else set()
        todo = [(c, r) for c, r in enumerate(chunks) if c not in finished]
        bar = None
        already = sum(len(chunks[c]) for c in finished)
        if progress is True:
            from tqdm import tqdm
            bar = tqdm(total=samples, initial=already, unit="flight", dynamic_ncols=True, smoothing=0.1)

        def on_done(chunk: int, table: pd.DataFrame) -> None:
            if store:
                store.write(chunk, table)
            else:
                results[chunk] = table
            if bar is not None:
                bar.update(len(table))
            elif callable(progress):
                progress(len(table), samples)

        try:
            if scheduler:
                _run_dask(spec, todo, scheduler, workers, on_done)
            else:
                _run_local(spec, todo, threads, on_done)
        finally:
            if bar is not None:
                bar.close()
        if store and not keep_table:
            table, summary, files = store.stream_outputs(len(chunks), make_summary)
            return table, summary, store.outdir, files
        if store:
            table = store.read_all(len(chunks))
        else:
            table = pd.concat([results[c] for c in range(len(chunks))], ignore_index=True)
        summary = make_summary(table)
        files = store.write_outputs(table, summary) if store else []
        return table, summary, (store.outdir if store else None), files
    finally:
        if store:
            store.close()


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o))


def _chunk_size(case: "_core.Case", chunk_size: int | None) -> int:
    if chunk_size is None:
        mc = json.loads(case.to_json()).get("montecarlo") or {}
        chunk_size = mc.get("chunk_size") or DEFAULT_CHUNK
    if int(chunk_size) < 1:
        raise _core.InputError(f"chunk_size = {chunk_size}: expected at least 1 sample per chunk")
    return int(chunk_size)


def _check_something_varies(case: CaseLike, loaded: "_core.Case", mc: Mapping[str, Any]) -> None:
    """Refuses a Monte Carlo run of identical flights: a case with no input to
    perturb and no failure to inject."""
    if mc.get("vary") or mc.get("fail"):
        return
    what = str(case) if isinstance(case, (str, os.PathLike)) else repr(loaded.name)
    has = "its [montecarlo] section has no [[montecarlo.vary]] or [[montecarlo.fail]]" \
        if json.loads(loaded.to_json()).get("montecarlo") is not None else "it has no [montecarlo] section"
    raise InputError(
        f"{what}: nothing to vary ({has}), so every sample would fly the same flight: add a [[montecarlo.vary]] "
        f"table (key = \"aerodynamics.scale.cd\", dist = \"normal\", relative_sd = 0.1) or a [[montecarlo.fail]] "
        f"to the case (see docs/montecarlo.md), or use `sdps sweep --set KEY=v1,v2` for chosen values",
        key="montecarlo")


# --- public API ---------------------------------------------------------------

def monte_carlo(case: CaseLike, samples: int | None = None, seed: int | None = None,
                scheduler: str | None = None, threads: int = 0, output: str | os.PathLike | None = None,
                resume: bool = False, overwrite: bool = False, chunk_size: int | None = None,
                workers: int | None = None,
                progress: bool | Callable[[int, int], None] | None = None,
                keep_table: bool = True) -> MonteCarloResult:
    """Runs the Monte Carlo dispersion of a case's ``[montecarlo]`` section.

    - ``samples``, ``seed``: override the case's values.
    - ``scheduler``: None (local threads, the default), ``"local"`` (a Dask
      LocalCluster of ``workers`` processes) or a Dask scheduler address.
    - ``threads``: local threads (0: one per core).
    - ``output``: a folder for the chunks, ``flights.parquet``/``.csv`` and
      ``summary.json``; with ``resume=True`` an interrupted run there is completed.
    - ``keep_table=False`` (with ``output``): bounded memory for a large run. The
      flights are flown a chunk at a time and each chunk goes to disk, the files
      are written chunk by chunk, and the returned table holds what the
      statistics read (every column but the text ``reason``; the full table is
      ``OUTPUT/flights.parquet``).

    Every key path, distribution and failure is checked before any flight runs
    (:class:`sdps.InputError`). Returns the table and the summary statistics.
    """
    loaded = load_case(case)
    mc = json.loads(loaded.to_json()).get("montecarlo") or {}
    _check_something_varies(case, loaded, mc)
    plan = _core.monte_carlo_plan(loaded, samples, seed)
    spec = _spec(loaded, "montecarlo", samples=plan.samples,
                 seed=int(seed if seed is not None else mc.get("seed", 0)))
    _PLANS[_digest(spec)] = plan

    def make_summary(table: pd.DataFrame) -> dict:
        summary = summarize(table, inputs=plan.input_names)
        summary.update({"case": loaded.name, "samples": plan.samples, "seed": spec["seed"],
                        "launch_site": _launch_site(loaded)})
        return summary

    if not keep_table and output is None:
        raise InputError("keep_table=False needs an output folder (the table is written there)", key="keep_table")
    table, summary, outdir, files = _execute(spec, plan.samples, _chunk_size(loaded, chunk_size), output, resume,
                                             overwrite, threads, scheduler, workers, progress, make_summary,
                                             keep_table)
    return MonteCarloResult(table, summary, outdir, files)


def parse_set(text: str) -> tuple[str, list]:
    """``KEY=v1,v2,...`` -> (key, values); a value is read as JSON when it can be
    (numbers, true/false, quoted strings), else taken as a string (file names)."""
    if "=" not in text:
        raise _core.InputError(f"--set {text!r}: expected KEY=v1,v2,...")
    key, _, rest = text.partition("=")
    key = key.strip()
    if not key or not rest.strip():
        raise _core.InputError(f"--set {text!r}: expected KEY=v1,v2,... with a key and at least one value")
    values = []
    for item in rest.split(","):
        item = item.strip()
        try:
            values.append(json.loads(item))
        except ValueError:
            values.append(item)
    return key, values


def sweep(case: CaseLike, sets: Iterable[tuple[str, Sequence[Any]]] | Mapping[str, Sequence[Any]],
          threads: int = 0, output: str | os.PathLike | None = None, resume: bool = False,
          overwrite: bool = False, chunk_size: int | None = None, scheduler: str | None = None,
          workers: int | None = None, progress=None) -> MonteCarloResult:
    """Flies every combination of the values given per key (the last key varies
    fastest), with the Monte Carlo runner; the same table and summary."""
    loaded = load_case(case)
    items = list(sets.items()) if isinstance(sets, Mapping) else list(sets)
    sets_list = [[str(k), list(v)] for k, v in items]
    plan = _core.sweep_plan(loaded, json.dumps(sets_list))
    spec = _spec(loaded, "sweep", sets=sets_list)
    _PLANS[_digest(spec)] = plan

    def make_summary(table: pd.DataFrame) -> dict:
        summary = summarize(table, inputs=plan.input_names, ellipses=False)
        summary.update({"case": loaded.name, "samples": plan.samples, "sets": sets_list,
                        "launch_site": _launch_site(loaded)})
        return summary

    table, summary, outdir, files = _execute(spec, plan.samples, _chunk_size(loaded, chunk_size), output, resume,
                                             overwrite, threads, scheduler, workers, progress, make_summary)
    return MonteCarloResult(table, summary, outdir, files)
