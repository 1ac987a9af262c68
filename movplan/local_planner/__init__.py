"""The local planner L of Section 3.2: ``slide`` and recursive ``shove_aside``.

``slide`` hill-climbs the robot toward a subgoal without moving anything. When it is stuck,
the fictitious rectangle W enclosing the straight sweep from the robot to the subgoal is built
and every object with d(B, W) <= 0 is shoved along the gradient of d(B, W). An object that
runs into another while moving makes the other one move (the recursion, with W replaced by
the pushing object) before it may continue. Contact is modelled the paper's way: an object may
penetrate another by at most ``contact_tolerance`` (one ``shove_step``) before the penetrated
one must move.

Modules in pipeline order: ``context`` (what a move shares), ``slide``, ``step_checks``,
``shove`` (shove_aside and W), ``move`` (L itself).
"""

from .context import ONE_STEP_PER_CALL, ROUNDING, Context, Motion, Runs, as_points
from .move import LocalResult, local_move
from .shove import SHOVE_ANGLES, Chain, Pusher, Shoved, shove_aside, sweep_rectangle
from .slide import SLIDE_ANGLES, slide
from .step_checks import StepChecks, check_steps, step_checks

__all__ = [
    "ONE_STEP_PER_CALL",
    "ROUNDING",
    "SHOVE_ANGLES",
    "SLIDE_ANGLES",
    "Chain",
    "Context",
    "LocalResult",
    "Motion",
    "Pusher",
    "Runs",
    "Shoved",
    "StepChecks",
    "as_points",
    "check_steps",
    "local_move",
    "shove_aside",
    "slide",
    "step_checks",
    "sweep_rectangle",
]
