"""undergrowth.control: behaviour-based obstacle avoidance in closed loop (paper Sec. III,
VII, VIII-B).

    import undergrowth as ug
    from undergrowth import control
    res = control.drive("forest_trail", ug.Config(), sensor="ravon_lms291_pan", max_time=300)
    res.summary()   # time, mean speed, creep time, tactile contacts, back-offs, collisions

Modules: ``behaviours`` (iB2C-style behaviours and fusion), ``network`` (their wiring),
``vehicle`` (RAVON's double-Ackermann / crab kinematics), ``perception`` (our Pipeline, two
baselines and the truth upper bound), ``planner`` (the route over the map's critical cells, the
navigation layer above the behaviours), ``loop`` (the closed loop), ``evaluate``
(``undergrowth sim-eval``).
"""

from __future__ import annotations

from undergrowth.control.loop import DriveResult, drive
from undergrowth.control.vehicle import ControlParams, Vehicle

__all__ = ["ControlParams", "DriveResult", "Vehicle", "drive"]
