"""The paper's figures and tables, each a function from a config to the files it writes.

Every function returns a `Report`: the files written and the key numbers, which the runner prints. Every path
drawn has passed the shared validator (planners' `plan` guarantees it; `common.plan_checked` re-checks); fig. 10
draws eqs. 6-9's maneuvers themselves, at d_mins where the two Star rules differ, collision-checked where drawn on
the scene.

- `paper`: fig. 3 (offsets), fig. 4 and A2 (PA, Taha's labels), figs. 9 and 11 (the pipeline's stages);
- `comparisons`: fig. 10 (the Star maneuver, paper rule beside minimal rule, at two d_mins) and several planners
  side by side;
- `reverse`: legs of PS driven in reverse against the paper's planner (beyond the paper);
- `common`: what they and the appendices share (`Report`, saving figures and tables, the path legend).

`KINDS` maps each config `kind` to its function (the appendices' are in `experiments.appendix.KINDS`).
"""

from experiments.figures.comparisons import side_by_side, star_detail
from experiments.figures.paper import offsets, pipeline, preliminary_path
from experiments.figures.reverse import reverse_legs

KINDS = {"side_by_side": side_by_side, "offsets": offsets, "preliminary_path": preliminary_path,
         "pipeline": pipeline, "star_detail": star_detail, "reverse_legs": reverse_legs}

__all__ = ["KINDS", "offsets", "pipeline", "preliminary_path", "reverse_legs", "side_by_side", "star_detail"]
