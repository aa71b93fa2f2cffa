"""Beyond the paper, on the paper's stages (used only through their public functions):

- `planner`: `star-plus`, the paper's pipeline as a guide, made short and footprint-exact; its phases in `run`
  (`direct`, `guides`, `ends`, `improve`), its settings in `settings`;
- `shortcut`: a guide shortened by exact Reeds-Shepp connections (a DAG of its poses; `connections` ranks them);
- `ends`: the end planner, a bounded search over exact strokes rooted at a tight end (and aimed at the goal as the
  last resort);
- `reverse`: legs of PS driven in reverse (a leg policy of the pipeline; the planner `star-reverse`);
- `post`: star-plus's shortener as a post-processor of any planner (`<planner>+shortcut`).

Importing the package registers `star-plus` and `star-reverse` (the `starplanner.planners` entry point).
"""

from starplanner.plus import planner, post, reverse  # noqa: F401  (registers the planners and `+shortcut`)
