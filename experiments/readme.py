"""`python -m experiments.readme`: copy the study and perf results into the marked sections of the docs pages, so
the numbers the docs quote are the ones in paper_figures/ (run after `compare`, `anytime`, `benchmr_parking` and
`perf`). `docs/results.md` gets the paired headline of each group of suites (`<!-- headline-heldout -->`, `-hard`,
`-older`, from compare/headline.md), time to quality (`<!-- quality-heldout -->`, `-hard`, from
anytime/quality.md), the baselines' tuning (`<!-- tuning -->`, the table of tune/tuning.md) and the Bench-MR
queries (`<!-- benchmr -->`, from benchmr_parking_queries.md);
`docs/performance.md` gets the perf bullets (`<!-- perf -->`, from perf/perf_summary.json). `TARGETS` says which
page holds which block; a page missing its marker is an error naming both."""

from __future__ import annotations

import re
from pathlib import Path

from experiments.perf.summary import PerfSummary

ROOT = Path(__file__).resolve().parent.parent
FIG = ROOT / "paper_figures"
RESULTS = "docs/results.md"
PERF = "docs/performance.md"
#: Every generated block: its tag (`<!-- tag -->` ... `<!-- /tag -->`) -> the page (relative to ROOT) that holds it.
TARGETS = {"headline-heldout": RESULTS, "headline-hard": RESULTS, "headline-older": RESULTS,
           "quality-heldout": RESULTS, "quality-hard": RESULTS, "tuning": RESULTS, "benchmr": RESULTS, "perf": PERF}


def _fill(text: str, tag: str, body: str, page: str = "the page") -> str:
    pattern = re.compile(rf"(<!-- {tag} -->\n).*?(<!-- /{tag} -->)", re.S)
    if not pattern.search(text):
        raise SystemExit(f"{page} has no <!-- {tag} --> section")
    return pattern.sub(lambda m: m.group(1) + body.rstrip() + "\n" + m.group(2), text)


def perf_lines(p: PerfSummary) -> str:
    """The perf page's generated block: one bullet per measurement, from a perf study's summary.

    Parameters
    ----------
    p : PerfSummary
        As the study wrote it (`PerfSummary.from_json`).

    Returns
    -------
    str
        Markdown bullets; a figure the run did not measure (NaN or None) shows as n/a.
    """
    def f(v, spec=".3g"):
        return "n/a" if v is None or v != v else format(v, spec)

    def lengths(key: str) -> str:
        row = p.ompl_length_median_at.get(key, {})
        return ", ".join(f"{t} {f(v, '.1f')}" for t, v in row.items() if v == v)

    total, per_query = p.many_queries_total_speedup, p.many_queries_per_query_speedup
    reach = p.reached_star_length_fraction
    return "\n".join([
        "- Shortest-path stage (polygons -> PA, build plus one query): "
        f"**{f(p.speedup_vs_extremitypathfinder_at_400)}x** faster than extremitypathfinder "
        f"{p.machine.get('extremitypathfinder')} (with numba) at 400 vertices,"
        f" {f(p.speedup_vs_brute_force_at_400)}x faster than brute-force all-pairs visibility, and "
        f"{f(p.speedup_vs_own_full_graph_at_1000)}x faster than building our own full reduced graph at 1000;"
        f" identical path lengths (largest relative difference {f(p.max_length_rel_diff)}). Largest map:"
        f" {p.largest_map_vertices} vertices in {f(p.largest_map_total_s)} s, peak {f(p.largest_map_peak_mb)}"
        " MB (Python-side).",
        "- The peer's own use, prepare once and query k = 20 start/goal pairs on one map (`many_queries.md`): "
        f"{f(total.get(400))}x faster in total at 400 vertices ({f(per_query.get(400))}x per query), "
        f"{f(total.get(1000))}x at 1000 ({f(per_query.get(1000))}x per query).",
        f"- Star planner end to end: median {f(p.star_paper_scenes_median_ms)} ms on the paper's scenes, "
        f"{f(p.star_random_scenes_median_ms)} ms on the random suites; per scene (median of repeats): "
        + ", ".join(f"{k} {f(v, '.1f')} ms" for k, v in p.star_median_ms_per_scene.items())
        + f"; time grows as vertices^{f(p.star_time_vs_vertices_exponent, '.2f')} (fitted;"
        " `star_vs_vertices.png`), split by stage in `star_stages.md`.",
        f"- Footprint checker: {f(p.checker_vectorised_poses_per_s, ',.0f')} poses/s vectorised, "
        f"{f(p.checker_single_poses_per_s, ',.0f')} poses/s one at a time (median of repeats).",
        "- OMPL, the motion check per-state against batched (same run, `ompl_checker_share.md`): share of planning"
        f" time in collision checking {f(100 * p.ompl_checker_share_median_per_state, '.0f')}% -> "
        f"{f(100 * p.ompl_checker_share_median_batched, '.0f')}% (median over RRT*, BIT*, RRT-Connect); motions "
        f"checked per second of checking {f(p.ompl_motions_per_checker_s_median_per_state, ',.0f')} -> "
        f"{f(p.ompl_motions_per_checker_s_median_batched, ',.0f')} "
        f"(**{f(p.ompl_motions_per_s_ratio_batched_over_per_state, '.2g')}x**); RRT* iterations per second "
        f"{f(p.rrtstar_iterations_per_s_median_per_state, ',.0f')} -> "
        f"{f(p.rrtstar_iterations_per_s_median_batched, ',.0f')}.",
        "- Median path length reached (m, `ompl_anytime_lengths.md`): "
        + "; ".join(f"{k}: {lengths(k)}" for k in p.ompl_length_median_at)
        + f". Batched RRT* at 3 s over per-state RRT* at 20 s: "
        f"{f(p.rrtstar_batched_3s_over_per_state_20s_length_median, '.3f')} (median ratio).",
        "- Time to reach the star planner's path length (median over scenes and seeds; fraction that reached it):"
        + "".join(f" {k}: {f(v)} s ({f(100 * reach[k], '.0f')}%);"
                  for k, v in p.time_to_star_length_median_s.items() if k != "star"),
    ])


def sections(md: str) -> dict[str, str]:
    """The `## ` sections of a report file (`headline.md`, `quality.md`) by the first word of their title
    ("held-out", "hard", "older"), each without its title line."""
    out: dict[str, str] = {}
    for part in re.split(r"^## ", md, flags=re.M)[1:]:
        title, _, body = part.partition("\n")
        out[title.split()[0].lower()] = body.strip()
    return out


GROUPS = {"held-out": "heldout", "hard": "hard", "older": "older"}  # report group -> tag suffix


def main() -> int:
    pages = {page: (ROOT / page).read_text() for page in sorted(set(TARGETS.values()))}

    def fill(tag: str, body: str) -> None:
        page = TARGETS[tag]
        pages[page] = _fill(pages[page], tag, body, page)

    for study, tag in (("compare", "headline"), ("anytime", "quality")):
        f = FIG / study / ("headline.md" if tag == "headline" else "quality.md")
        if f.exists():
            for group, body in sections(f.read_text()).items():
                if group not in GROUPS:
                    continue
                name = f"{tag}-{GROUPS[group]}"
                if name in TARGETS:
                    fill(name, body)
                else:
                    print(f"note: {f.name}'s {group} section has no <!-- {name} --> block in any docs page")
    tuning = FIG / "tune" / "tuning.md"  # `python -m experiments.run tune`: its table, without the page's title
    if tuning.exists():
        fill("tuning", "\n".join(line for line in tuning.read_text().splitlines() if line.startswith("|")))
    bm = FIG / "benchmr_parking_queries.md"  # every derived query (`python -m experiments.run benchmr_parking`)
    if bm.exists():
        fill("benchmr", bm.read_text())
    perf = FIG / "perf" / "perf_summary.json"
    if perf.exists():
        fill("perf", perf_lines(PerfSummary.from_json(perf)))
    for page, text in pages.items():
        path = ROOT / page
        if path.read_text() != text:
            path.write_text(text)
            print(f"updated {path}")
        else:
            print(f"unchanged {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
