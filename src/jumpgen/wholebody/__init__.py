"""Whole-body resolution (§II-F): task-space references to a joint trajectory.

Modules, from the vocabulary up:

- `layout`: names of the reduced state ``s`` and its parts;
- `sagittal`: the map between ``s`` and Pinocchio's full ``q`` / ``v``;
- `kinematics`: the Pinocchio quantities at one state, shared by the tasks;
- `tasks`: one task per file (toe, angular momentum, COM, arm, foot pitch) and their list;
- `limits`: one limit per file (joint velocity, joint range);
- `kkt`: the tasks and limits assembled into one KKT system, once;
- `problem`, `reference_samples`: the static set-up and the sampled references;
- `ground_phase`: the integration to take-off; `flight`: the ballistic part;
- `trajectory_assembly`, `trajectory`, `violations`: the output and its checks;
- `resolution`: `resolve_wholebody`, the entry point; `body_model`: the planner's body.
"""

from __future__ import annotations
