"""RAVON's behaviour network: the behaviours of ``behaviours.py`` wired with inhibitions and
fusion nodes (iB2C style, paper Sec. III and VII).

    back_off        inhibits  slow_down, tactile_creep, stop_critical, evade_critical,
                              follow_path, turn_around (it owns the robot while it backs off)
    turn_around     inhibits  slow_down, tactile_creep, stop_critical, evade_critical,
                              follow_path (it owns the robot while it reverses)
    evade_critical  inhibits  follow_path (its steering takes over as it grows active)
    motion fusion   weighted by activity over follow_path, evade_critical, back_off,
                    turn_around
    safety fusion   the smallest allowed forward speed over slow_down, tactile_creep,
                    stop_critical (backing off is limited by back_off itself: the rear map)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from undergrowth.control.behaviours import (
    BackOff,
    Command,
    EvadeCritical,
    FollowPath,
    Perception,
    SlowDown,
    State,
    StopCritical,
    TactileCreep,
    TurnAround,
    min_speed_fusion,
    weighted_fusion,
)
from undergrowth.control.vehicle import ControlParams

__all__ = ["Decision", "Network"]


@dataclass(frozen=True)
class Decision:
    """The network's cycle: the fused command, the allowed speed, the mode (the most telling
    active behaviour) and every behaviour's state."""

    command: Command
    allowed: float
    mode: str
    states: dict[str, State]
    mark: tuple[float, float] | None = None


class Network:
    """Builds the behaviours for a vehicle (``ug.Config().vehicle``) and runs one cycle per
    ``step(perception)``."""

    def __init__(self, vehicle: Any, params: ControlParams | None = None) -> None:
        self.vehicle = vehicle
        self.p = params if params is not None else ControlParams()
        self.follow = FollowPath(vehicle, self.p)
        self.slow = SlowDown(vehicle, self.p)
        self.creep = TactileCreep(vehicle, self.p)
        self.stop = StopCritical(vehicle, self.p)
        self.evade = EvadeCritical(vehicle, self.p)
        self.back = BackOff(vehicle, self.p, evade=self.evade)
        self.turn = TurnAround(vehicle, self.p)
        self._stopped = False

    def step(self, p: Perception) -> Decision:
        self.back.observe(p, self._stopped)
        self.creep.observe(p)
        self.turn.observe(p)
        back = self.back.evaluate(p)
        if back.a > 0.0 and self.turn.forward:
            self.turn.active = False  # a K-turn's forward leg met something: backing off ends it
        mark, self.back.mark = self.back.mark, None
        turn = self.turn.evaluate(p, back.a)
        reverse = max(back.a, turn.a)
        slow = self.slow.evaluate(p, reverse)
        creep = self.creep.evaluate(p, reverse)
        stop = self.stop.evaluate(p, reverse)
        evade = self.evade.evaluate(p, reverse)
        follow = self.follow.evaluate(p, max(reverse, evade.a))
        _, motion = weighted_fusion([follow, evade, back, turn])
        allowed = min_speed_fusion([slow, creep, stop], self.vehicle.max_speed)
        squeeze = evade.a > 0.0 and evade.u.speed <= self.p.squeeze_speed
        if squeeze:  # squeezing through a gap only the narrow margin leaves
            allowed = min(allowed, self.p.squeeze_speed)
        speed = min(motion.speed, allowed) if motion.speed > 0.0 else motion.speed
        self._stopped = stop.a > 0.0
        if back.a > 0.0:
            mode = "back_off"
        elif turn.a > 0.0:
            mode = "turn_around"
        elif stop.a > 0.0:
            mode = "stop"
        elif creep.a > 0.0:
            mode = "creep"
        elif squeeze:
            mode = "squeeze"
        elif evade.a > 0.0:
            mode = "evade"
        elif slow.a > 0.0:
            mode = "slow"
        elif follow.a > 0.0:
            mode = "follow"
        else:
            mode = "done"
        states = {s.name: s for s in (follow, slow, creep, stop, evade, back, turn)}
        cmd = Command(speed, motion.curvature, motion.crab)
        return Decision(cmd, allowed, mode, states, mark)
