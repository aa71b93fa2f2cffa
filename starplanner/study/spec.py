"""What a study is: its config (planners x scenes x seeds x budgets), the runs it expands to, and the results
table's columns.

A config is a plain mapping (YAML or JSON; `experiments/configs/compare.yaml` is the built-in study): `planners`
(names, or `{name, params, label, suites, seeds}`: `label` names the entry in the tables, `suites` restricts it to
some, `seeds` replaces the study's seeds for it),
the scenes as registered `suites` (`starplanner.suites`: the built-in ones and any plugin's) and/or `scenes` (scene
files or globs, relative to the config file; a file's suite is its folder's name), `seeds`, `budgets` (seconds),
`scenes_per_suite` (a count, or per suite with a `default`; 3 without), `suite_budgets` (per suite, planner-name
substring -> seconds), `suite_seeds` (per suite, the randomised planners' seeds in place of `seeds`), `plugins`
(modules or files that register planners or suites), `reference` (the label the report compares every other
planner with), `groups` (headline group title -> its suites; default one group of every headline suite) and
`best_known` (a best-known lengths file, relative to the config) and `independent` (a runs table, `runs.csv.gz`, of
planners that share no code with star-plus: the headline's second, independent reference). Every field is checked
before anything runs (`fields.study_field_problem`, then every planner's declared parameters). `expand` turns a
config into its runs once; a `RunSpec` is what crosses to a worker (pickled, or as JSON to a subprocess).
"""

from __future__ import annotations

import glob
import hashlib
import json
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from starplanner.files import read_mapping
from starplanner.study.fields import study_field_problem

# The results table, defined once: each column and its dtype, in table order, every quantity with its unit in its
# name. A run's spec fills the first group; its outcome the rest (the shared metrics and the path only when it
# solved; the CPU time of the planning process and its children, and where and beside how many runs it ran).
SPEC_DTYPES = {"study": "string", "run_id": "string", "planner": "string", "params": "string", "label": "string",
               "suite": "string", "scene": "string", "scene_sha": "string", "seed": "int64", "budget_s": "float64"}
# `starplanner.metrics.Metrics` field -> results column
METRIC_NAMES = {"length": "length_m", "cusps": "cusps", "max_curvature": "max_curvature_per_m",
                "normalized_curvature": "normalized_curvature_rad", "aol": "aol_rad_per_m",
                "min_clearance": "min_clearance_m", "mean_clearance": "mean_clearance_m",
                "collision_free": "collision_free", "start_position_error": "start_position_error_m",
                "goal_position_error": "goal_position_error_m", "goal_heading_error": "goal_heading_error_rad",
                "valid": "valid"}
METRIC_DTYPES = {"length_m": "float64", "cusps": "Int64", "max_curvature_per_m": "float64",
                 "normalized_curvature_rad": "float64", "aol_rad_per_m": "float64", "min_clearance_m": "float64",
                 "mean_clearance_m": "float64", "collision_free": "boolean", "start_position_error_m": "float64",
                 "goal_position_error_m": "float64", "goal_heading_error_rad": "float64", "valid": "boolean"}
OUTCOME_DTYPES = {"status": "string", "reason": "string", "planning_time_s": "float64", "cpu_time_s": "float64",
                  "wall_time_s": "float64", "validator_rejected": "bool", **METRIC_DTYPES, "path": "string",
                  "convergence": "string",
                  "pa_source": "string",  # star planners: where PA came from (exact, taha, ...; star/candidates.py)
                  "workers": "Int64", "cores": "Int64", "cpu_model": "string"}  # runs at once, the machine's
DTYPES = {**SPEC_DTYPES, **OUTCOME_DTYPES}
COLUMNS = list(DTYPES)
METRIC_COLUMNS = list(METRIC_DTYPES)


def outcome(status: str, reason: str | None, planning_time: float, wall_time: float, **values: Any) -> dict:
    """One run's outcome: every outcome column, None where the run gave nothing (times in seconds)."""
    unknown = set(values) - set(OUTCOME_DTYPES)
    if unknown:
        raise KeyError(f"not results columns: {', '.join(sorted(unknown))}")
    row = dict.fromkeys(OUTCOME_DTYPES)
    row.update(status=status, reason=reason, planning_time_s=planning_time, wall_time_s=wall_time,
               validator_rejected=False)
    row.update(values)
    return row


def scene_sha(scene_dict: dict) -> str:
    """A short hash of a scene's file form: what identifies a scene across studies (names can be reused)."""
    return hashlib.sha1(json.dumps(scene_dict, sort_keys=True).encode()).hexdigest()[:16]


def planner_label(entry: dict) -> str:
    """How a study's tables name a planner entry: its `label`, else the name with any params (`name[k=v]`)."""
    if entry.get("label"):
        return str(entry["label"])
    params = entry.get("params") or {}
    return entry["name"] + (f"[{','.join(f'{k}={v}' for k, v in sorted(params.items()))}]" if params else "")


@dataclass(frozen=True)
class RunSpec:
    """One run of a study: a planner entry on one scene with one seed and budget; what a worker is given."""

    planner: str
    params: dict
    suite: str
    scene: str
    scene_dict: dict
    seed: int
    budget: float
    plugins: tuple[str, ...] = ()  # modules the worker imports first (planners outside the registry)
    label: str = ""  # how the tables name the planner entry (`planner_label`)
    workers: int | None = None  # runs of the study at once (the runner sets it; not part of the run's identity)

    @property
    def run_id(self) -> str:
        key = json.dumps([self.planner, self.params, self.suite, self.scene, self.scene_dict, self.seed,
                          self.budget], sort_keys=True)
        return hashlib.sha1(key.encode()).hexdigest()[:16]

    def to_json(self) -> str:
        """The spec as JSON (a subprocess's stdin); `from_json` gives it back equal."""
        return json.dumps({f.name: getattr(self, f.name) for f in fields(self)})

    @classmethod
    def from_json(cls, text: str) -> RunSpec:
        d = json.loads(text)
        return cls(**{**d, "plugins": tuple(d.get("plugins", ()))})


@dataclass
class StudyConfig:
    """A study: planners (each `{"name": ..., "params": {...}}`), built-in suites and/or scene files, seeds,
    budgets (s), and the options described in the module's docstring."""

    name: str
    planners: list[dict]
    suites: list[str]
    scenes_per_suite: int | dict[str, int]
    seeds: list[int]
    budgets: list[float]
    # per suite, planner-name substring -> budget (first match wins), e.g. {bench-mr: {"-rs": 15, "-dubins": 45}}
    suite_budgets: dict[str, dict[str, float]] = field(default_factory=dict)
    suite_seeds: dict[str, list[int]] = field(default_factory=dict)  # per suite, the randomised planners' seeds
    plugins: list[str] = field(default_factory=list)
    scenes: list[str] = field(default_factory=list)  # scene files, resolved (absolute paths)
    reference: str | None = None  # the label the report compares every other with (default: the first planner)
    groups: dict[str, list[str]] = field(default_factory=dict)  # headline group title -> suites (default: one)
    best_known: str | None = None  # a best-known lengths file (`study.best`), resolved
    independent: str | None = None  # a runs table of planners sharing no code with star-plus, resolved


KEYS = {"name", "description", "planners", "suites", "scenes", "scenes_per_suite", "seeds", "budgets",
        "suite_budgets", "suite_seeds", "plugins", "reference", "groups", "best_known", "independent",
        "quick"}


def scene_files(patterns: list[str], base: Path | None = None) -> list[str]:
    """The scene files `patterns` name (paths or globs, relative to `base`), in order, each once; ValueError
    naming a pattern that matches no file."""
    out: list[str] = []
    for pat in patterns:
        full = pat if base is None or Path(pat).is_absolute() else str(base / pat)
        hits = sorted(glob.glob(full, recursive=True)) if glob.has_magic(full) else ([full] if Path(full).is_file()
                                                                                     else [])
        hits = [h for h in hits if Path(h).is_file()]
        if not hits:
            raise ValueError(f"scenes: {pat!r} matches no scene file")
        out += [str(Path(h).resolve()) for h in hits if str(Path(h).resolve()) not in out]
    return out


def check_planners(planners: list[dict], plugins: list[str]) -> None:
    """Every planner registered (after loading `plugins`) and its params checked by its declarations, each label
    used once; one-line ValueError naming what is wrong (an unknown name suggests the closest ones)."""
    from starplanner.params import resolve
    from starplanner.registry import load_plugin, planner_factory

    for mod in plugins:
        load_plugin(mod)
    labels = [planner_label(p) for p in planners]
    if dup := sorted({x for x in labels if labels.count(x) > 1}):
        raise ValueError(f"planners: the label(s) {', '.join(dup)} are given twice (set 'label' to tell them apart)")
    for p in planners:
        try:
            cls = planner_factory(p["name"])
        except KeyError as exc:
            raise ValueError(exc.args[0]) from None
        resolve(cls.parameters, dict(p.get("params", {})), p["name"])


def study_config(d: dict, source: str = "study", base: Path | None = None) -> StudyConfig:
    """A checked `StudyConfig` from its mapping form (`base`: where relative scene and best-known paths start)."""
    from starplanner.suites import suite_names

    unknown = set(d) - KEYS
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {', '.join(sorted(unknown))}")
    for k in ("planners", "seeds", "budgets"):
        if not d.get(k):
            raise ValueError(f"{source}: '{k}' must be a non-empty list")
    if not d.get("suites") and not d.get("scenes"):
        raise ValueError(f"{source}: give 'suites' (registered suite names) or 'scenes' (scene files or globs)")
    if problem := study_field_problem(d):
        raise ValueError(f"{source}: {problem}")
    planners = [p if isinstance(p, dict) else {"name": p} for p in d["planners"]]
    try:
        check_planners(planners, list(d.get("plugins") or []))  # loads the plugins (their suites too)
        scenes = scene_files([str(s) for s in d.get("scenes") or []], base)
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None
    labels = [planner_label(p) for p in planners]
    ref = d.get("reference")
    if ref is not None and ref not in labels:
        raise ValueError(f"{source}: reference {ref!r} is not a planner label; labels: {', '.join(labels)}")
    suites, known = list(d.get("suites") or []), suite_names()
    for name in [*suites, *(x for g in (d.get("groups") or {}).values() for x in g)]:
        if name not in known:
            raise ValueError(f"{source}: unknown suite {name!r}; known: {', '.join(known)}")
    best = d.get("best_known")
    if best is not None:
        best = str(Path(best) if base is None or Path(best).is_absolute() else (base / best).resolve())
        if not Path(best).is_file():
            raise ValueError(f"{source}: best_known: no such file {best}")
    independent = d.get("independent")
    if independent is not None:
        independent = str(Path(independent) if base is None or Path(independent).is_absolute()
                          else (base / independent).resolve())
        if not Path(independent).is_file():
            raise ValueError(f"{source}: independent: no such file {independent}")
    per = d.get("scenes_per_suite", 3)
    per = {str(k): int(v) for k, v in per.items()} if isinstance(per, dict) else int(per)
    return StudyConfig(d.get("name", Path(source).stem), planners, suites, per,
                       [int(s) for s in d["seeds"]], [float(b) for b in d["budgets"]],
                       {str(k): {str(a): float(b) for a, b in v.items()}
                        for k, v in (d.get("suite_budgets") or {}).items()},
                       {str(k): [int(x) for x in v] for k, v in (d.get("suite_seeds") or {}).items()},
                       list(d.get("plugins") or []), scenes, ref,
                       {str(k): list(v) for k, v in (d.get("groups") or {}).items()}, best, independent)


def load_study_config(path: Path, quick: bool = False) -> StudyConfig:
    """The study config in `path` (its `quick` section laid over it with `quick`); ValueError, one line."""
    d = read_mapping(path, ValueError)
    if quick:
        if "quick" not in d:
            raise ValueError(f"{path}: no 'quick' section")
        d = {**d, **d["quick"]}
    d.pop("quick", None)
    return study_config(d, str(path), Path(path).parent)


def _file_scenes(files: list[str]):
    """(suite, scene) for each scene file: the suite is the file's folder's name."""
    from starplanner.scene import load_scene

    seen: dict[tuple[str, str], str] = {}
    for f in files:
        scene = load_scene(f)
        suite = Path(f).parent.name or "scenes"
        if (suite, scene.name) in seen:
            raise ValueError(f"{f}: scene name {scene.name!r} is also the name of {seen[(suite, scene.name)]} in "
                             f"suite {suite!r}; give the scenes different names")
        seen[(suite, scene.name)] = f
        yield suite, scene


def expand(cfg: StudyConfig) -> list[RunSpec]:
    """Every run of the study, once. Deterministic planners run once per scene and budget (the first seed)."""
    from starplanner.registry import is_deterministic
    from starplanner.suites import suite

    pairs = []
    for suite_name in cfg.suites:
        per = cfg.scenes_per_suite
        n = per.get(suite_name, per.get("default", 3)) if isinstance(per, dict) else per
        pairs += [(suite_name, scene) for scene in suite(suite_name, n)]
    pairs += list(_file_scenes(cfg.scenes))
    specs = []
    for suite_name, scene in pairs:
        sd = scene.to_dict()
        overrides = cfg.suite_budgets.get(suite_name, {})
        for p in cfg.planners:
            if p.get("suites") and suite_name not in p["suites"]:
                continue  # an entry restricted to some suites (a Dubins planner for the forward-only scenes)
            suite_seeds = p.get("seeds") or cfg.suite_seeds.get(suite_name, cfg.seeds)  # the entry's own first
            seeds = suite_seeds[:1] if is_deterministic(p["name"]) else suite_seeds
            for budget in cfg.budgets:
                b = next((v for k, v in overrides.items() if k in p["name"]), budget)
                for seed in seeds:
                    specs.append(RunSpec(p["name"], dict(p.get("params", {})), suite_name, scene.name, sd,
                                         seed, float(b), tuple(cfg.plugins), planner_label(p)))
    return specs
