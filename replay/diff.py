"""``movplan diff``: semantic comparison of two runs, or of two suites of runs.

Two runs are equivalent when their event streams agree message by message (topics, and
every field within ``rtol``/``atol``), fields named in ``ignore`` aside. By default the
wall-clock field (``planning_time_s``) and the environment (``movplan_version``,
``libraries``) are ignored: they are reported, but they are not behaviour.
"""

from __future__ import annotations

import json
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from movplan.compare import Difference, first_difference
from movplan.events import RunManifest, RunResult
from recorder.errors import RecorderError
from recorder.summary import load_summary

from .errors import ReplayError
from .reader import Log

DEFAULT_IGNORE = frozenset({"planning_time_s", "movplan_version", "libraries"})


@dataclass(frozen=True, slots=True)
class Divergence:
    seq: int
    topic: str
    field: str
    a: Any
    b: Any

    def __str__(self) -> str:
        return f"seq {self.seq} {self.topic} {self.field}: {self.a!r} != {self.b!r}"


@dataclass
class RunDiff:
    a: str
    b: str
    same_scene: bool
    param_changes: dict[str, tuple[Any, Any]]
    first: Divergence | None
    summary: dict[str, tuple[Any, Any]]
    #: the first divergence past the manifest: where the planner's behaviour parts
    first_behaviour: Divergence | None = None
    environment: dict[str, tuple[Any, Any]] = field(default_factory=dict)

    @property
    def equivalent(self) -> bool:
        return self.first is None

    def to_json(self) -> dict[str, Any]:
        return {
            "a": self.a,
            "b": self.b,
            "equivalent": self.equivalent,
            "same_scene": self.same_scene,
            "param_changes": {k: list(v) for k, v in self.param_changes.items()},
            "first_divergence": None
            if self.first is None
            else {
                "seq": self.first.seq,
                "topic": self.first.topic,
                "field": self.first.field,
                "a": self.first.a,
                "b": self.first.b,
            },
            "first_behaviour_divergence": None
            if self.first_behaviour is None
            else {
                "seq": self.first_behaviour.seq,
                "topic": self.first_behaviour.topic,
                "field": self.first_behaviour.field,
                "a": self.first_behaviour.a,
                "b": self.first_behaviour.b,
            },
            "summary": {k: list(v) for k, v in self.summary.items()},
            "environment": {k: list(v) for k, v in self.environment.items()},
        }


def _where(d: Difference | None) -> tuple[str, Any, Any] | None:
    return None if d is None else (d.where, d.a, d.b)


def _summary(log: Log) -> dict[str, Any]:
    res = log.messages[-1].event if log.messages else None
    if not isinstance(res, RunResult):
        return {"status": "(unfinished)"}
    out: dict[str, Any] = {"status": res.status}
    out.update({f"cost.{k}": v for k, v in res.cost.items()})
    out.update({f"counters.{k}": v for k, v in res.counters.items()})
    out["planning_time_s"] = res.planning_time_s
    return out


def diff_runs(
    a: Log,
    b: Log,
    *,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    ignore: frozenset[str] = DEFAULT_IGNORE,
) -> RunDiff:
    ma, mb = a.manifest, b.manifest
    if ma is None or mb is None:
        raise ReplayError(f"{a.source if ma is None else b.source}: no manifest: not a run log")
    params = {
        k: (ma.params.get(k), mb.params.get(k))
        for k in sorted(set(ma.params) | set(mb.params))
        if ma.params.get(k) != mb.params.get(k)
    }
    env = {
        k: (getattr(ma, k), getattr(mb, k))
        for k in ("movplan_version", "libraries")
        if getattr(ma, k) != getattr(mb, k)
    }
    first = behaviour = None
    for x, y in zip(a.messages, b.messages, strict=False):
        here = None
        if x.topic != y.topic:
            here = Divergence(x.sequence, x.topic, "(topic)", x.topic, y.topic)
        else:
            d = _where(
                first_difference(
                    json.loads(x.data), json.loads(y.data), rtol=rtol, atol=atol, ignore=ignore
                )
            )
            if d:
                here = Divergence(x.sequence, x.topic, *d)
        if here is not None:
            first = first or here
            if x.topic != "/run/manifest":
                behaviour = here
                break
    if behaviour is None and len(a.messages) != len(b.messages):
        n = min(len(a.messages), len(b.messages))
        behaviour = Divergence(n, "(end)", "messages", len(a.messages), len(b.messages))
        first = first or behaviour
    sa, sb = _summary(a), _summary(b)
    summary = {k: (sa.get(k), sb.get(k)) for k in list(sa) + [k for k in sb if k not in sa]}
    return RunDiff(
        a.source,
        b.source,
        ma.scene_digest == mb.scene_digest,
        params,
        first,
        summary,
        first_behaviour=behaviour,
        environment=env,
    )


def format_run_diff(d: RunDiff) -> str:
    lines = [
        f"A  {d.a}",
        f"B  {d.b}",
        f"scene       {'same' if d.same_scene else 'DIFFERENT'} (digest)",
        "parameters  "
        + (
            "same"
            if not d.param_changes
            else ", ".join(f"{k}: {a!r} -> {b!r}" for k, (a, b) in d.param_changes.items())
        ),
    ]
    if d.environment:
        lines.append("environment " + ", ".join(f"{k} differs" for k in d.environment))
    lines.append(
        "verdict     " + ("equivalent" if d.equivalent else f"DIFFERENT, first at {d.first}")
    )
    if d.first_behaviour is not None and d.first_behaviour != d.first:
        lines.append(f"behaviour   first parts at {d.first_behaviour}")
    width = max(len(k) for k in d.summary)
    lines.append(f"\n{'':<{width}}  {'A':>14}  {'B':>14}")
    for k, (x, y) in d.summary.items():
        mark = "" if x == y else "  *"
        lines.append(f"{k:<{width}}  {_fmt(x):>14}  {_fmt(y):>14}{mark}")
    return "\n".join(lines)


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


# ---------------------------------------------------------------------------------- suites


@dataclass
class SuiteDiff:
    rows: list[dict[str, Any]]
    aggregate: dict[str, Any]
    regressions: list[str]

    @property
    def ok(self) -> bool:
        return not self.regressions


def diff_suites(
    a: Path,
    b: Path,
    *,
    max_cost_regression: float = 0.02,
    max_time_regression: float = 0.20,
    max_success_drop: float = 0.0,
    min_time_runs: int = 10,
    time_floor_s: float = 0.05,
) -> SuiteDiff:
    """Compare two suites. Time is judged only where it can be: runs of at least
    ``time_floor_s`` in both suites (shorter ones are mostly noise on a shared machine), and
    only when at least ``min_time_runs`` of them are paired; the thresholds are in the
    verdict."""
    try:
        ra, rb = load_summary(a), load_summary(b)
    except RecorderError as exc:
        raise ReplayError(str(exc)) from None
    keys = sorted(set(ra) | set(rb))
    rows = []
    cost_ratios, time_ratios, changed = [], [], []
    for key in keys:
        x, y = ra.get(key), rb.get(key)
        row: dict[str, Any] = {
            "scene": key[0],
            "seed": key[1],
            "status_a": x and x["status"],
            "status_b": y and y["status"],
        }
        if x and y:
            if x["status"] != y["status"]:
                changed.append(f"{key[0]} seed {key[1]}: {x['status']} -> {y['status']}")
            if x["status"] == y["status"] == "success" and x["cost_total"] > 0:
                row["cost_ratio"] = y["cost_total"] / x["cost_total"]
                cost_ratios.append(row["cost_ratio"])
            if x["time_s"] > 0:
                row["time_ratio"] = y["time_s"] / x["time_s"]
                if min(x["time_s"], y["time_s"]) >= time_floor_s:
                    time_ratios.append(row["time_ratio"])
        rows.append(row)

    def rate(r: dict[tuple[str, int], dict[str, Any]]) -> float:
        return float(sum(v["status"] == "success" for v in r.values())) / max(1, len(r))

    agg: dict[str, Any] = {
        "runs_a": len(ra),
        "runs_b": len(rb),
        "success_rate_a": rate(ra),
        "success_rate_b": rate(rb),
        "median_cost_ratio": statistics.median(cost_ratios) if cost_ratios else None,
        "median_time_ratio": statistics.median(time_ratios) if time_ratios else None,
        "changed_status": changed,
        "only_in_a": [f"{k[0]} seed {k[1]}" for k in keys if k not in rb],
        "only_in_b": [f"{k[0]} seed {k[1]}" for k in keys if k not in ra],
    }
    reg = []
    if agg["success_rate_b"] < agg["success_rate_a"] - max_success_drop - 1e-12:
        reg.append(
            f"success rate fell from {agg['success_rate_a']:.1%} to {agg['success_rate_b']:.1%}"
        )
    mc = agg["median_cost_ratio"]
    if mc is not None and mc > 1 + max_cost_regression:
        reg.append(f"median cost ratio {mc:.4f} exceeds {1 + max_cost_regression:.4f}")
    mt = agg["median_time_ratio"]
    agg["thresholds"] = {
        "max_cost_regression": max_cost_regression,
        "max_time_regression": max_time_regression,
        "max_success_drop": max_success_drop,
        "min_time_runs": min_time_runs,
        "time_floor_s": time_floor_s,
    }
    agg["time_judged_runs"] = len(time_ratios)
    agg["time_judged"] = len(time_ratios) >= min_time_runs
    if agg["time_judged"] and mt is not None and mt > 1 + max_time_regression:
        reg.append(f"median time ratio {mt:.3f} exceeds {1 + max_time_regression:.3f}")
    lost = [c for c in changed if c.endswith("-> no_path") or c.endswith("-> budget_exhausted")]
    if lost:
        reg.append(f"{len(lost)} run(s) no longer succeed: " + "; ".join(lost[:5]))
    if agg["only_in_a"]:
        reg.append(f"{len(agg['only_in_a'])} run(s) missing from B")
    return SuiteDiff(rows, agg, reg)


def format_suite_diff(d: SuiteDiff) -> str:
    lines = [f"{'scene':<28} {'seed':>4}  {'A':<16} {'B':<16} {'cost B/A':>9} {'time B/A':>9}"]
    for r in d.rows:
        cr = f"{r['cost_ratio']:.4f}" if "cost_ratio" in r else "-"
        tr = f"{r['time_ratio']:.3f}" if "time_ratio" in r else "-"
        lines.append(
            f"{r['scene']:<28} {r['seed']:>4}  {r['status_a']!s:<16} "
            f"{r['status_b']!s:<16} {cr:>9} {tr:>9}"
        )
    a = d.aggregate
    lines += [
        "",
        f"runs               {a['runs_a']} -> {a['runs_b']}",
        f"success rate       {a['success_rate_a']:.1%} -> {a['success_rate_b']:.1%}",
        f"median cost ratio  {_ratio(a['median_cost_ratio'], 4)}",
        f"median time ratio  {_ratio(a['median_time_ratio'], 3)}"
        + (
            ""
            if a["time_judged"]
            else f"  (not judged: {a['time_judged_runs']} paired runs of at least "
            f"{a['thresholds']['time_floor_s'] * 1000:g} ms, fewer than "
            f"{a['thresholds']['min_time_runs']})"
        ),
        f"changed status     {len(a['changed_status'])}",
    ]
    lines += [f"  {c}" for c in a["changed_status"]]
    t = a["thresholds"]
    lines.append(
        f"thresholds         cost +{t['max_cost_regression']:.1%}, time "
        f"+{t['max_time_regression']:.1%}, success -{t['max_success_drop']:.1%}"
    )
    lines.append("verdict            " + ("no regression" if d.ok else "REGRESSION"))
    lines += [f"  {r}" for r in d.regressions]
    return "\n".join(lines)


def _ratio(v: float | None, digits: int) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


__all__ = ["DEFAULT_IGNORE", "RunManifest", "diff_runs", "diff_suites"]
