"""A study's results as a Planner Arena database (http://plannerarena.org): OMPL's benchmark schema."""

from __future__ import annotations

import json
import math
import platform
import sqlite3
from pathlib import Path

import pandas as pd

from starplanner.planner import SOLVED, Status


def export_planner_arena(df: pd.DataFrame, path: Path) -> Path:
    """An SQLite database in OMPL's benchmark schema (what ompl_benchmark_statistics writes), one experiment
    per scene and budget, one row in `runs` per run, convergence samples in `progress`."""
    if path.exists():
        path.unlink()
    conn = sqlite3.connect(path)
    c = conn.cursor()
    c.executescript("""
        CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL,
            timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024),
            cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);
        CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL,
            settings TEXT);
        CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
        CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
            time REAL, solved BOOLEAN, status ENUM, approximate_solution BOOLEAN, correct_solution BOOLEAN,
            solution_length REAL, solution_clearance REAL, solution_segments INTEGER, cusps INTEGER,
            max_curvature REAL, normalized_curvature REAL, aol REAL, length_ratio REAL, seed INTEGER,
            FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
            FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
        CREATE TABLE progress (runid INTEGER, time REAL, best_cost REAL, PRIMARY KEY (runid, time),
            FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
    """)
    statuses = [s.value for s in Status]
    c.executemany("INSERT INTO enums VALUES (?,?,?)", [("status", i, s) for i, s in enumerate(statuses)])
    planner_ids = {}
    for (label, params), _ in df.groupby(["label", "params"], sort=True):
        c.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", (label, params))
        planner_ids[(label, params)] = c.lastrowid
    import starplanner

    for (scene, budget), g in df.groupby(["scene", "budget_s"], sort=True):
        c.execute("INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname,"
                  " cpuinfo, date, seed, setup) VALUES (?,?,?,?,?,?,?,?,datetime('now'),?,?)",
                  (f"{g['suite'].iloc[0]}/{scene}", float(g["wall_time_s"].sum()), float(budget), 0.0, len(g),
                   f"starplanner {starplanner.__version__}", platform.node(),
                   platform.processor() or platform.machine(),
                   ",".join(map(str, sorted(set(g["seed"])))), json.dumps({"suite": g["suite"].iloc[0]})))
        exp = c.lastrowid
        for r in g.itertuples(index=False):
            ok = r.status == SOLVED
            segs = len(json.loads(r.path)) if ok and isinstance(r.path, str) else None
            c.execute("INSERT INTO runs (experimentid, plannerid, time, solved, status, approximate_solution,"
                      " correct_solution, solution_length, solution_clearance, solution_segments, cusps,"
                      " max_curvature, normalized_curvature, aol, length_ratio, seed) VALUES"
                      " (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                      (exp, planner_ids[(r.label, r.params)], float(r.planning_time_s), int(ok),
                       statuses.index(r.status), 0, int(bool(ok and r.valid)), _num(r.length_m),
                       _num(r.min_clearance_m), segs, None if pd.isna(r.cusps) else int(r.cusps),
                       _num(r.max_curvature_per_m), _num(r.normalized_curvature_rad), _num(r.aol_rad_per_m),
                       _num(getattr(r, "length_ratio", None)), int(r.seed)))
            run = c.lastrowid
            if isinstance(r.convergence, str):
                seen = set()
                for t, cost in json.loads(r.convergence):
                    if t not in seen:
                        seen.add(t)
                        c.execute("INSERT INTO progress VALUES (?,?,?)", (run, float(t), float(cost)))
    conn.commit()
    conn.close()
    return path


def _num(v):
    return None if v is None or (isinstance(v, float) and math.isnan(v)) or pd.isna(v) else float(v)


def _num(v):
    return None if v is None or (isinstance(v, float) and math.isnan(v)) or pd.isna(v) else float(v)
