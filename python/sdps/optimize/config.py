"""The ``[optimize]`` section of a case: design variables, objectives,
constraints, the Monte Carlo of each candidate and the range polygon.

The core keeps the section as written (``Case.optimize``, any table) and a
flight ignores it; this module reads and checks it. Every mistake is an
:class:`sdps.InputError` naming the key (``optimize.variables[1].high``), the
value and what was expected, before any flight runs.

Quantities (docs/optimize.md):

- without ``statistic``: a number of the nominal flight's summary
  (``apogee_agl_m``, ``static_margin_at_rail_exit_cal``, ``max_mach``,
  ``max_acceleration_m_s2``, ``impact_distance_m``...), a deployment's
  ``deployment.<name>.speed_m_s`` (also ``.altitude_agl_m``, ``.time_s``), or
  ``range_margin_m`` (how far inside ``[optimize.range]`` the impact is; < 0
  outside);
- with ``statistic`` (``mean``, ``sd``, ``min``, ``max``, ``median``, ``p95``,
  ``p99.7``...): that statistic of a column of the candidate's Monte Carlo table
  (``[montecarlo]`` of the case, ``[optimize.robust]`` samples);
- ``probability_inside_range`` (the fraction of the candidate's Monte Carlo
  flights that land inside the polygon) and ``ellipse_50_margin_m``,
  ``ellipse_95_margin_m``, ``ellipse_997_margin_m`` (how far the landing ellipse
  of that level stays inside it; < 0 where it crosses the boundary).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, Mapping

from sdps.errors import InputError

__all__ = ["Variable", "Term", "Study", "parse", "SAMPLERS", "RANGE_QUANTITIES", "ELLIPSE_LEVELS"]

SAMPLERS = ("tpe", "nsga2", "cmaes", "random")
#: Ellipse quantities and their probabilities (the levels of sdps.ellipses.DEFAULT_PROBABILITIES).
ELLIPSE_LEVELS = {"ellipse_50_margin_m": 0.5, "ellipse_95_margin_m": 0.95, "ellipse_997_margin_m": 0.997}
#: Quantities of a candidate's whole Monte Carlo (no statistic: they are one already).
RANGE_QUANTITIES = ("probability_inside_range", *ELLIPSE_LEVELS)
_STATISTIC = re.compile(r"mean|sd|min|max|median|p(\d+(?:\.\d+)?)")
_VARIABLE_KEYS = {"key", "low", "high", "step", "log", "integer", "choices", "name"}
_OBJECTIVE_KEYS = {"maximize", "minimize", "quantity", "target", "statistic"}
_CONSTRAINT_KEYS = {"quantity", "min", "max", "statistic"}
_TOP_KEYS = {"sampler", "trials", "batch", "seed", "startup_trials", "variables", "objectives", "constraints",
             "robust", "range"}


def _invalid(key: str, value: Any, expected: str) -> InputError:
    return InputError(f"{key} = {value!r}: expected {expected}", key=key, value=repr(value), expected=expected)


def _unknown(where: str, table: Mapping, allowed: set) -> None:
    extra = sorted(set(table) - allowed)
    if extra:
        raise InputError(f"{where}.{extra[0]}: unknown key (expected one of: {', '.join(sorted(allowed))})",
                         key=f"{where}.{extra[0]}", expected=", ".join(sorted(allowed)))


def _number(key: str, value: Any, integer: bool = False) -> float:
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not math.isfinite(value):
        raise _invalid(key, value, "a whole number" if integer else "a finite number")
    return value


@dataclass(frozen=True)
class Variable:
    """A design variable: a key path of the case and its range or choices."""

    key: str
    kind: str  # "float", "int" or "choice"
    low: float | None = None
    high: float | None = None
    step: float | None = None
    log: bool = False
    choices: tuple = ()

    def contains(self, value: Any) -> bool:
        if self.kind == "choice":
            return value in self.choices
        return self.low <= value <= self.high


@dataclass(frozen=True)
class Term:
    """An objective or a constraint on one quantity.

    ``sense`` is ``maximize``, ``minimize`` or ``target`` (minimise
    |quantity - target|) for objectives, ``constraint`` for constraints
    (feasible when ``min <= value <= max``)."""

    key: str  # where it is in the case, for messages
    quantity: str
    sense: str
    statistic: str | None = None
    target: float | None = None
    min: float | None = None
    max: float | None = None

    @property
    def robust(self) -> bool:
        """Needs a Monte Carlo of each candidate."""
        return self.statistic is not None or self.quantity in RANGE_QUANTITIES

    @property
    def label(self) -> str:
        q = f"{self.statistic}({self.quantity})" if self.statistic else self.quantity
        if self.sense == "target":
            return f"|{q} - {self.target:g}|"
        return q

    @property
    def axis_label(self) -> str:
        """The quantity itself (figures plot it, not |Q - T|)."""
        q = f"{self.statistic}({self.quantity})" if self.statistic else self.quantity
        return f"{q} (target {self.target:g})" if self.sense == "target" else q

    def score(self, value: float) -> float:
        """The number the optimiser minimises or maximises (objectives)."""
        return abs(value - self.target) if self.sense == "target" else value

    def violation(self, value: float) -> float:
        """Optuna's constraint convention: <= 0 feasible, the amount by which a bound is missed otherwise.
        A missing value (NaN: no impact, a failed flight) is infeasible."""
        if not math.isfinite(value):
            return math.inf
        over = [self.min - value] if self.min is not None else []
        over += [value - self.max] if self.max is not None else []
        return max(over)


@dataclass
class Study:
    """The checked ``[optimize]`` section."""

    variables: list[Variable]
    objectives: list[Term]
    constraints: list[Term] = field(default_factory=list)
    sampler: str = "tpe"
    trials: int = 100
    batch: int = 8
    seed: int = 0
    startup_trials: int | None = None
    robust_samples: int = 100
    robust_seed: int | None = None
    range_north_east_m: list[tuple[float, float]] | None = None
    range_given_as: str | None = None

    @property
    def robust(self) -> bool:
        return any(t.robust for t in [*self.objectives, *self.constraints])

    @property
    def directions(self) -> list[str]:
        return ["maximize" if t.sense == "maximize" else "minimize" for t in self.objectives]

    @property
    def terms(self) -> list[Term]:
        return [*self.objectives, *self.constraints]

    def settings(self) -> dict:
        """What the study's trials depend on (stored with the study: a resume with other settings is refused)."""
        return {
            "variables": [v.__dict__ | {"choices": list(v.choices)} for v in self.variables],
            "objectives": [t.__dict__ for t in self.objectives],
            "constraints": [t.__dict__ for t in self.constraints],
            "sampler": self.sampler, "batch": self.batch, "seed": self.seed, "startup_trials": self.startup_trials,
            "robust_samples": self.robust_samples, "robust_seed": self.robust_seed,
            "range_north_east_m": self.range_north_east_m,
        }


def _variable(i: int, v: Any) -> Variable:
    where = f"optimize.variables[{i}]"
    if not isinstance(v, Mapping):
        raise _invalid(where, v, "a table with key and low/high or choices")
    _unknown(where, v, _VARIABLE_KEYS)
    key = v.get("key")
    if not isinstance(key, str) or not key.strip():
        raise _invalid(f"{where}.key", key, "a key path of the case (\"vehicle.components.fins.span_m\")")
    if "choices" in v:
        choices = v["choices"]
        for k in ("low", "high", "step", "log", "integer"):
            if k in v:
                raise InputError(f"{where}.{k}: not used with choices (a variable has low/high or choices)",
                                 key=f"{where}.{k}")
        if not isinstance(choices, list) or len(choices) < 2 or not all(
                isinstance(c, (str, int, float, bool)) for c in choices):
            raise _invalid(f"{where}.choices", choices, "a list of at least two strings or numbers")
        if len(set(map(repr, choices))) != len(choices):
            raise _invalid(f"{where}.choices", choices, "distinct choices")
        return Variable(key=key, kind="choice", choices=tuple(choices))
    for k in ("low", "high"):
        if k not in v:
            raise InputError(f"{where}.{k}: missing: a variable needs low and high (or choices)",
                             key=f"{where}.{k}", expected="a number")
    integer = v.get("integer", False)
    if not isinstance(integer, bool):
        raise _invalid(f"{where}.integer", integer, "true or false")
    low = _number(f"{where}.low", v["low"], integer)
    high = _number(f"{where}.high", v["high"], integer)
    if not low < high:
        raise _invalid(f"{where}.high", high, f"a bound above low = {low}")
    step = v.get("step")
    if step is not None:
        step = _number(f"{where}.step", step, integer)
        if step <= 0 or step > high - low:
            raise _invalid(f"{where}.step", step, f"a step > 0 and at most high - low = {high - low:g}")
    log = v.get("log", False)
    if not isinstance(log, bool):
        raise _invalid(f"{where}.log", log, "true or false")
    if log and low <= 0:
        raise _invalid(f"{where}.low", low, "a bound > 0 with log = true")
    if log and step is not None and not integer:
        raise InputError(f"{where}.step: not used with log = true", key=f"{where}.step")
    return Variable(key=key, kind="int" if integer else "float", low=low, high=high, step=step, log=log)


def _statistic(where: str, t: Mapping) -> str | None:
    s = t.get("statistic")
    if s is None:
        return None
    m = _STATISTIC.fullmatch(s) if isinstance(s, str) else None
    if m is None or (m.group(1) is not None and not 0.0 < float(m.group(1)) < 100.0):
        raise _invalid(f"{where}.statistic", s,
                       "mean, sd, min, max, median or a percentile pNN with 0 < NN < 100 (\"p95\", \"p99.7\")")
    return s


def _quantity(where: str, q: Any, statistic: str | None) -> str:
    if not isinstance(q, str) or not q.strip():
        raise _invalid(where, q, "the name of a summary quantity (\"apogee_agl_m\")")
    if q in RANGE_QUANTITIES and statistic is not None:
        raise InputError(f"{where}: {q} is a quantity of the whole Monte Carlo; it takes no statistic",
                         key=where, value=q)
    return q


def _objective(i: int, t: Any) -> Term:
    where = f"optimize.objectives[{i}]"
    if not isinstance(t, Mapping):
        raise _invalid(where, t, "a table: maximize = Q, minimize = Q, or quantity = Q with target = T")
    _unknown(where, t, _OBJECTIVE_KEYS)
    given = [k for k in ("maximize", "minimize", "target") if k in t]
    if len(given) != 1:
        raise InputError(f"{where}: give one of maximize = Q, minimize = Q, or quantity = Q with target = T "
                         f"(given: {', '.join(given) or 'none'})", key=where)
    statistic = _statistic(where, t)
    if given[0] == "target":
        if "quantity" not in t:
            raise InputError(f"{where}.quantity: missing: a target needs the quantity it is for", key=f"{where}.quantity")
        q = _quantity(f"{where}.quantity", t["quantity"], statistic)
        return Term(where, q, "target", statistic, target=_number(f"{where}.target", t["target"]))
    if "quantity" in t:
        raise InputError(f"{where}.quantity: not used with {given[0]} (it names the quantity)", key=f"{where}.quantity")
    return Term(where, _quantity(f"{where}.{given[0]}", t[given[0]], statistic), given[0], statistic)


def _constraint(i: int, t: Any) -> Term:
    where = f"optimize.constraints[{i}]"
    if not isinstance(t, Mapping):
        raise _invalid(where, t, "a table: quantity = Q with min and/or max")
    _unknown(where, t, _CONSTRAINT_KEYS)
    statistic = _statistic(where, t)
    if "quantity" not in t:
        raise InputError(f"{where}.quantity: missing", key=f"{where}.quantity", expected="a summary quantity")
    q = _quantity(f"{where}.quantity", t["quantity"], statistic)
    lo = _number(f"{where}.min", t["min"]) if "min" in t else None
    hi = _number(f"{where}.max", t["max"]) if "max" in t else None
    if lo is None and hi is None:
        raise InputError(f"{where}.min: missing: a constraint needs min, max or both", key=f"{where}.min")
    if lo is not None and hi is not None and not lo < hi:
        raise _invalid(f"{where}.max", hi, f"a bound above min = {lo}")
    return Term(where, q, "constraint", statistic, min=lo, max=hi)


def _count(key: str, value: Any, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise _invalid(key, value, f"a whole number >= {least}")
    return value


def _range(section: Any, pad: Any) -> tuple[list[tuple[float, float]], str]:
    where = "optimize.range"
    if not isinstance(section, Mapping):
        raise _invalid(where, section, "a table with north_east_m or latitude_longitude_deg")
    _unknown(where, section, {"north_east_m", "latitude_longitude_deg"})
    given = [k for k in ("north_east_m", "latitude_longitude_deg") if k in section]
    if len(given) != 1:
        raise InputError(f"{where}: give the polygon as north_east_m = [[n, e], ...] (m from the pad) or "
                         f"latitude_longitude_deg = [[lat, lon], ...]", key=where)
    name = given[0]
    points = section[name]
    ok = isinstance(points, list) and len(points) >= 3 and all(
        isinstance(p, list) and len(p) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                    and math.isfinite(x) for x in p) for p in points)
    if not ok:
        raise _invalid(f"{where}.{name}", points, "a list of at least 3 [a, b] pairs of finite numbers")
    if name == "latitude_longitude_deg":
        if pad is None:
            raise InputError(f"{where}.{name}: needs the case's launch site; give north_east_m without a case",
                             key=f"{where}.{name}")
        lat = [p[0] for p in points]
        if any(abs(x) > 90 for x in lat):
            raise _invalid(f"{where}.{name}", points, "latitudes within [-90, 90] deg")
        north, east = pad.north_east(lat, [p[1] for p in points])
        pts = [(float(n), float(e)) for n, e in zip(north, east)]
    else:
        pts = [(float(p[0]), float(p[1])) for p in points]
    from shapely.geometry import Polygon

    poly = Polygon([(e, n) for n, e in pts])
    if not poly.is_valid or poly.area <= 0:
        raise _invalid(f"{where}.{name}", points, "a simple polygon (its edges do not cross) with an area")
    return pts, name


def parse(section: Any, pad: Any = None) -> Study:
    """Checks an ``[optimize]`` table (a dict); ``pad`` is the launch site's
    :class:`sdps.geo.PadFrame`, for a range given in latitude and longitude."""
    if not isinstance(section, Mapping):
        raise _invalid("optimize", section, "a table ([optimize] in the case)")
    _unknown("optimize", section, _TOP_KEYS)
    variables = section.get("variables")
    if not isinstance(variables, list) or not variables:
        raise InputError("optimize.variables: missing: add a [[optimize.variables]] table (key, low, high)",
                         key="optimize.variables", expected="at least one design variable")
    parsed = [_variable(i, v) for i, v in enumerate(variables)]
    keys = [v.key for v in parsed]
    for i, k in enumerate(keys):
        if k in keys[:i]:
            raise _invalid(f"optimize.variables[{i}].key", k, "a key not already a variable")
    objectives = section.get("objectives")
    if not isinstance(objectives, list) or not objectives:
        raise InputError("optimize.objectives: missing: add a [[optimize.objectives]] table (maximize = "
                         "\"apogee_agl_m\")", key="optimize.objectives", expected="at least one objective")
    constraints = section.get("constraints", [])
    if not isinstance(constraints, list):
        raise _invalid("optimize.constraints", constraints, "a list of [[optimize.constraints]] tables")
    study = Study(variables=parsed, objectives=[_objective(i, t) for i, t in enumerate(objectives)],
                  constraints=[_constraint(i, t) for i, t in enumerate(constraints)])
    study.sampler = section.get("sampler", "nsga2" if len(study.objectives) > 1 else "tpe")
    if study.sampler not in SAMPLERS:
        raise _invalid("optimize.sampler", study.sampler, " or ".join(f'"{s}"' for s in SAMPLERS))
    if study.sampler == "cmaes":
        if len(study.objectives) > 1:
            raise _invalid("optimize.sampler", "cmaes", "tpe, nsga2 or random with several objectives")
        if study.constraints:
            raise _invalid("optimize.sampler", "cmaes", "tpe, nsga2 or random with constraints (CMA-ES takes none)")
        if any(v.kind == "choice" for v in study.variables):
            raise _invalid("optimize.sampler", "cmaes", "tpe, nsga2 or random with choices (CMA-ES takes numbers)")
    study.trials = _count("optimize.trials", section.get("trials", 100), 1)
    study.batch = _count("optimize.batch", section.get("batch", 8), 1)
    study.seed = _count("optimize.seed", section.get("seed", 0), 0)
    if "startup_trials" in section:
        study.startup_trials = _count("optimize.startup_trials", section["startup_trials"], 0)
    robust = section.get("robust", {})
    if not isinstance(robust, Mapping):
        raise _invalid("optimize.robust", robust, "a table with samples and seed")
    _unknown("optimize.robust", robust, {"samples", "seed"})
    study.robust_samples = _count("optimize.robust.samples", robust.get("samples", 100), 3)
    if "seed" in robust:
        study.robust_seed = _count("optimize.robust.seed", robust["seed"], 0)
    if "range" in section:
        study.range_north_east_m, study.range_given_as = _range(section["range"], pad)
    for t in study.terms:
        if t.quantity in RANGE_QUANTITIES + ("range_margin_m",) and study.range_north_east_m is None:
            raise InputError(f"{t.key}: {t.quantity} needs the range polygon: add [optimize.range] with "
                             f"north_east_m or latitude_longitude_deg", key=t.key, value=t.quantity)
    return study
