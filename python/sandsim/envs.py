"""Gymnasium environments on sand (registered on ``import sandsim`` when
Gymnasium is installed): ``sandsim/HexapodWalk-v0`` and
``sandsim/BurrowerDig-v0``.

``sandsim/HexapodWalk-v0``: the RHex-style hexapod of ``worlds/hexapod.toml``
(5 kg, six C-legs) on the paper's glass beads; the policy drives the six hip
joints.

- **Action** ``Box(-1, 1, (6,), float32)``: each hip's velocity command as a
  fraction of ``max_hip_speed`` (rad/s), held for one control period of
  ``control_steps`` simulation steps (default 20 x 1 ms).
- **Observation** ``Box((29,), float32)``: base height (m), base
  orientation (quaternion x, y, z, w), base velocity (m/s, world frame),
  base angular velocity (rad/s), the hips' angles as sin and cos (12) and
  their velocities (rad/s, 6). Hip order: ``hip_lf, hip_lm, hip_lh, hip_rf,
  hip_rm, hip_rh``.
- **Reward** per control period: the base's forward (x) speed over it (m/s)
  minus ``effort_cost`` times the mean squared action.
- **Termination**: the base turned over (its up axis below the horizontal)
  or buried (its origin below the surface). **Truncation**: after
  ``episode_seconds`` of simulated time.
- **Reset** goes back to a snapshot of the built world (no rebuild), unless
  ``randomize_medium`` is set: then each reset draws the medium's alpha
  (25 to 45) and friction (0.3 to 0.5) from the seeded generator and builds
  the world again.

``sandsim/BurrowerDig-v0``: the burrower of ``worlds/burrower.toml``, a 5 kg
pad on the sand with a prismatic ram (40 N at most, 0.4 m of travel) that
drives a cone-tipped probe down.

- **Action** ``Box(-1, 1, (1,), float32)``: the ram's effort as a fraction
  of its 40 N limit, held for one control period.
- **Observation** ``Box((4,), float32)``: the probe tip's depth (m), the
  ram's extension (m) and speed (m/s), the pad's height (m).
- **Reward**: the tip's gain in depth over the period (m) per second of it,
  minus ``effort_cost`` times the squared action.
- **Termination**: none (the pad cannot turn over: it rests on the sand).
  **Truncation**: after ``episode_seconds``. Reset and ``randomize_medium``
  as for the hexapod.
"""

from __future__ import annotations

import math
import pathlib
from typing import Any, Dict, Optional, Tuple

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import Sim, load

DATA = pathlib.Path(__file__).resolve().parent / "data"


class _SandEnv(gym.Env):
    """What the environments share: a world built from a scene file, reset
    to its snapshot, or to a world with a medium drawn from the seed."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        world: pathlib.Path,
        control_steps: int,
        episode_seconds: float,
        randomize_medium: bool,
        render_mode: Optional[str],
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        if control_steps < 1:
            raise ValueError(f"control_steps must be >= 1, got {control_steps}")
        self._scene = load(world)
        self._scene.duration = episode_seconds
        self.control_steps = control_steps
        self.randomize_medium = randomize_medium
        self._build()

    def _build(self) -> None:
        self.sim = Sim(self._scene)
        self.robot = self.sim.robots[0]
        self._start = self.sim.state()

    def _observation(self) -> np.ndarray:
        raise NotImplementedError

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        if self.randomize_medium:
            self._scene.set_medium(
                alpha=float(self.np_random.uniform(25.0, 45.0)),
                friction=float(self.np_random.uniform(0.3, 0.5)),
            )
            self._build()
        else:
            self.sim.set_state(self._start)
        return self._observation(), {"medium": self._scene.medium}

    def _action(self, action: Any, n: int) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64).reshape(n)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"the action must be finite, got {a}")
        return np.clip(a, -1.0, 1.0)

    def _truncated(self) -> bool:
        return bool(self.sim.time >= self._scene.duration - 0.5 * self.sim.timestep)


class HexapodWalkEnv(_SandEnv):
    """The hexapod walking forward on sand (see the module doc)."""

    def __init__(
        self,
        world: Optional[str] = None,
        control_steps: int = 20,
        episode_seconds: float = 5.0,
        max_hip_speed: float = 2.0 * math.pi,
        effort_cost: float = 0.05,
        randomize_medium: bool = False,
        render_mode: Optional[str] = None,
    ) -> None:
        self.max_hip_speed = max_hip_speed
        self.effort_cost = effort_cost
        path = pathlib.Path(world) if world else DATA / "worlds" / "hexapod.toml"
        super().__init__(path, control_steps, episode_seconds, randomize_medium, render_mode)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)
        # Bounds beyond anything a walk on sand reaches (m, 1, m/s, rad/s).
        high = np.concatenate(
            [[10.0], np.ones(4), np.full(3, 1e3), np.full(3, 1e4), np.ones(12), np.full(6, 1e4)]
        ).astype(np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)

    def _observation(self) -> np.ndarray:
        position, quaternion = self.robot.base_pose()
        v, w = self.robot.base_twist()
        q = self.robot.joint_positions()
        obs = np.concatenate(
            [[position[2]], quaternion, v, w, np.sin(q), np.cos(q), self.robot.joint_velocities()]
        )
        return obs.astype(np.float32)

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        a = self._action(action, 6)
        x0 = self.robot.base_pose()[0][0]
        self.robot.command("velocity", a * self.max_hip_speed)
        self.sim.step(self.control_steps)
        position, quaternion = self.robot.base_pose()
        period = self.control_steps * self.sim.timestep
        reward = (position[0] - x0) / period - self.effort_cost * float(np.mean(a * a))
        x, y = quaternion[0], quaternion[1]
        up_z = 1.0 - 2.0 * (x * x + y * y)  # the base's z axis, its world z
        terminated = bool(up_z < 0.0 or position[2] < self._scene.medium["surface"])
        info = {"time": self.sim.time}
        return self._observation(), float(reward), terminated, self._truncated(), info


class BurrowerDigEnv(_SandEnv):
    """The burrower driving its probe into the sand (see the module doc)."""

    def __init__(
        self,
        world: Optional[str] = None,
        control_steps: int = 20,
        episode_seconds: float = 4.0,
        effort_cost: float = 1e-3,
        randomize_medium: bool = False,
        render_mode: Optional[str] = None,
    ) -> None:
        self.effort_cost = effort_cost
        path = pathlib.Path(world) if world else DATA / "worlds" / "burrower.toml"
        super().__init__(path, control_steps, episode_seconds, randomize_medium, render_mode)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        high = np.array([10.0, 1.0, 100.0, 10.0], dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)

    def _build(self) -> None:
        super()._build()
        self._probe = self.robot.foot_names.index("probe")

    def _tip_depth(self) -> float:
        return float(self.robot.foot_depths()[self._probe])

    def _observation(self) -> np.ndarray:
        ram = self.robot.joint_positions()[0]
        speed = self.robot.joint_velocities()[0]
        height = self.robot.base_pose()[0][2]
        return np.array([self._tip_depth(), ram, speed, height], dtype=np.float32)

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        a = self._action(action, 1)
        before = self._tip_depth()
        self.robot.command("effort", a * 40.0)
        self.sim.step(self.control_steps)
        period = self.control_steps * self.sim.timestep
        reward = (self._tip_depth() - before) / period - self.effort_cost * float(a[0] ** 2)
        info = {"time": self.sim.time}
        return self._observation(), float(reward), False, self._truncated(), info
