"""namo_edu — Joint Path and Push Planning Among Movable Obstacles, implemented to teach.

Emeli & Cosgun's planners (RRT-Connect with a shrinking footprint, means-end BFS push
planning with Level 1 / Level 2 search trees and Iterative-Deepening BFS) on a pymunk
world, with search traces that notebooks and widgets replay step by step.
"""

from .model import (
    NamoError,
    Obstacle,
    Pose,
    Push,
    PushOutcome,
    Scenario,
    ScenarioError,
    WorldState,
    load_scenario,
    save_scenario,
)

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
