"""A property-based fuzzer over the case files: mutate the examples the way
users and typos do, fly them, and check the invariants that make sdps safe to
trust on any input:

- no panic and no traceback: every failure is an ``sdps.SdpsError``
  (``InputError`` naming a key for rejected input);
- bounded work: every case finishes within a time limit (``deadline``);
- no silent NaN: a flight that ends normally has only finite numbers in its
  summary.

``make test`` runs a quick, derandomised pass (fixed examples, ~30 s). A long
run: ``SDPS_FUZZ_EXAMPLES=5000 .venv/bin/python -m pytest tests/test_fuzz.py -q``
(see docs/reliability.md for the numbers of such a run).
"""

from __future__ import annotations

import collections
import copy
import math
import os
import tomllib
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

import sdps  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
CASES = sorted(p for p in EXAMPLES.glob("*.toml")) + sorted((EXAMPLES / "nasa").glob("*.toml"))
EXAMPLE_COUNT = int(os.environ.get("SDPS_FUZZ_EXAMPLES", "300"))
#: Outcomes of the fuzzed cases, printed after a long run.
OUTCOMES: collections.Counter = collections.Counter()


@pytest.fixture(scope="module", autouse=True)
def report_outcomes():
    yield
    if "SDPS_FUZZ_EXAMPLES" in os.environ:
        print(f"\nfuzzed cases by outcome: {dict(OUTCOMES)}")


def load(path: Path) -> dict:
    case = tomllib.loads(path.read_text())
    # Files the case names are resolved against the example's folder.
    case.setdefault("simulation", {})
    # Keep each fuzzed flight short: the invariants do not need the descent.
    case["simulation"]["max_time_s"] = min(case["simulation"].get("max_time_s", 3600.0), 200.0)
    return case


def leaves(node, path=()):
    """Every (path, value) of the numbers and strings of a case tree."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, path + (i,))
    elif isinstance(node, (int, float, str, bool)):
        yield path, node


def set_at(node, path, value):
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


def delete_at(node, path):
    for p in path[:-1]:
        node = node[p]
    if isinstance(node, dict):
        del node[path[-1]]
    else:
        node.pop(path[-1])


FACTORS = [0.0, -1.0, 1e-300, 1e-9, 1e-3, 0.5, 2.0, 10.0, 1e3, 1e9, 1e300]
SPECIALS = [math.inf, -math.inf, "text", True, [1.0, 2.0, 3.0, 4.0], {}]


@st.composite
def mutated_case(draw):
    case = copy.deepcopy(load(draw(st.sampled_from(CASES))))
    for _ in range(draw(st.integers(1, 3))):
        items = list(leaves(case))
        if not items:
            break
        path, value = draw(st.sampled_from(items))
        kind = draw(st.sampled_from(["scale", "special", "delete", "unknown"]))
        if kind == "scale" and isinstance(value, (int, float)) and not isinstance(value, bool):
            set_at(case, path, value * draw(st.sampled_from(FACTORS)))
        elif kind == "special":
            set_at(case, path, copy.deepcopy(draw(st.sampled_from(SPECIALS))))
        elif kind == "delete" and len(path) > 1:
            delete_at(case, path)
        else:
            parent = case
            for p in path[:-1]:
                parent = parent[p]
            if isinstance(parent, dict):
                parent["no_such_key"] = 1.0
    return case


def finite_numbers(node) -> bool:
    if isinstance(node, dict):
        return all(finite_numbers(v) for v in node.values())
    if isinstance(node, list):
        return all(finite_numbers(v) for v in node)
    if isinstance(node, float):
        return math.isfinite(node)
    return True


@settings(max_examples=EXAMPLE_COUNT, deadline=10_000, derandomize="SDPS_FUZZ_EXAMPLES" not in os.environ,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated_case())
def test_any_mutated_case_is_refused_by_key_or_flies_to_finite_numbers(case):
    try:
        loaded = sdps.load_case(case, base_dir=EXAMPLES)
        flight = sdps.simulate(loaded, record=False)
    except sdps.InputError as exc:
        # Rejected input names what is wrong in one line.
        assert "\n" not in str(exc), str(exc)
        assert str(exc).strip(), "an empty message"
        OUTCOMES["rejected (InputError)"] += 1
        return
    except sdps.SdpsError as exc:
        OUTCOMES[f"rejected ({type(exc).__name__})"] += 1
        return  # a file or simulation error, named by its type
    OUTCOMES["failed flight (end reason says why)" if flight.failed else "flown"] += 1
    if not flight.failed:
        assert finite_numbers(flight.summary), flight.summary
