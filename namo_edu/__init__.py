"""namo_edu — Joint Path and Push Planning Among Movable Obstacles, implemented to teach.

Emeli & Cosgun's planners (RRT-Connect with a shrinking footprint, means-end BFS push
planning with Level 1 / Level 2 search trees and Iterative-Deepening BFS) on a pymunk
world, with search traces that notebooks and widgets replay step by step.

The modules, bottom layer first (design §3); units are cm, rad and s throughout:

* :mod:`namo_edu.polygon` — polygon maths: areas, centroids, convexity, overlap;
* :mod:`namo_edu.model` — scenarios, poses, world states and pushes (paper Sec. III);
  :mod:`namo_edu.files` — their JSON files;
* :mod:`namo_edu.geometry` — footprints, overlaps, swept regions, collision checks;
* :mod:`namo_edu.physics` — the only pymunk user: one simulated push (Sec. IV-B, V);
* :mod:`namo_edu.scenarios` — the paper's experiment room (Sec. V) and teaching scenes;
* :mod:`namo_edu.placement`, :mod:`namo_edu.rrt` — the straight path heuristic and the
  shrinking RRT-Connect (Sec. IV-A);
* :mod:`namo_edu.push_search` — means-end BFS push planning, Level 1, Level 2, …
  (Sec. IV-B, IV-C);
* :mod:`namo_edu.planners` — the ``rrt``, ``straight`` and ``mincol`` planners and
  their plan files; :mod:`namo_edu.validate` re-checks a plan independently;
* :mod:`namo_edu.trace` — the search trace every planner records;
* :mod:`namo_edu.readings` — the readings of the paper's open points, as named switches
  (design §1.1);
* :mod:`namo_edu.trials`, :mod:`namo_edu.runner`, :mod:`namo_edu.tables` — Table I's trials,
  their resumable runner and the table beside the paper's (Sec. V), all three re-exported
  by :mod:`namo_edu.experiments`; :mod:`namo_edu.reports` — Table I under
  each reading beside the paper's; :mod:`namo_edu.viz` — drawing;
  :mod:`namo_edu.cli` — the ``namo-edu`` command.

Examples
--------
>>> import namo_edu
>>> from namo_edu import scenarios
>>> scene = scenarios.fig3_scene()
>>> isinstance(scene, namo_edu.Scenario), scene.names
(True, ('o11', 'o12', 'o13', 'o14'))
"""

from .files import load_scenario, save_scenario
from .model import NamoError, Obstacle, Pose, Push, PushOutcome, Scenario, ScenarioError, WorldState

__version__ = "0.1.0"

__all__ = [
    "NamoError",
    "Obstacle",
    "Pose",
    "Push",
    "PushOutcome",
    "Scenario",
    "ScenarioError",
    "WorldState",
    "__version__",
    "load_scenario",
    "save_scenario",
]
