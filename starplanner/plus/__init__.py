"""Beyond the paper, on the paper's stages (used only through their public functions):

- `planner`: `star-plus`, the paper's pipeline as a guide, made short and footprint-exact;
- `shortcut`: a guide shortened by exact Reeds-Shepp connections (a DAG of its poses);
- `lattice`: a bounded lattice search with the exact footprint, the last resort;
- `reverse`: legs of PS driven in reverse (a leg policy of the pipeline; the planner `star-reverse`);
- `post`: the shortener as a post-processor of any planner (`<planner>+shortcut`).

Importing the package registers `star-plus` and `star-reverse` (the `starplanner.planners` entry point).
"""

from starplanner.plus import planner, post, reverse  # noqa: F401  (registers the planners and `+shortcut`)
