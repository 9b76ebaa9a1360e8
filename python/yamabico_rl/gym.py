"""The Yamabico reaching task as a Gymnasium environment.

``import yamabico_rl.gym`` registers ``yamabico_rl/YamabicoReach-v0``::

    import gymnasium, yamabico_rl.gym
    env = gymnasium.make("yamabico_rl/YamabicoReach-v0", observation="raw")
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(8)   # Fw/Fw

The simulator, the camera renderer, the tracker and the sonar quantizer are the C++ core the ROS nodes
and the trainer run (``yamabico_rl._core``): the observation is exactly what ``q_policy`` sees.

Observations (``observation=``):
  - ``"paper"``: the combined state of the paper, ``Discrete(11 x (nodes + 128))`` (2464 with the shipped
    12 x 8 Kohonen map): vision state * sonar states + sonar state.
  - ``"raw"``: ``Box(12,) float32``: the 7 front sonar ranges [m] (-90 ... +90 deg, 0 .. max_range), then
    the tracker's measures of the target blob: visible (0 or 1), centroid column and row (0 .. 1 of the
    image width and height), size measure (blob height / image height) and area (share of the image).
  - ``"image"``: ``Dict(raw=Box(12,), image=Box(0, 255, (height, width, 3), uint8))``, the camera image (RGB)
    the tracker saw.
Actions: ``Discrete(9)``, the wheel levels (left, right) = ((a // 3) - 1, (a % 3) - 1): 0 Bw/Bw .. 8 Fw/Fw.
Every step's ``info``: ``action_mask`` (int8, 9 entries: 0 for the actions the trainer never chooses, as
train.yaml's learning/reverse_actions says), ``outcome`` ("running", "success", "collision", "timeout"),
``state``, ``vision_state``, ``sonar_state`` (the paper's states, whatever the observation), ``steps``
(control periods of the episode) and ``periods`` (of this step).

Episodes, rewards and seeds are the trainer's: reward 1 on touching the target, train.yaml's
learning/collision_reward on touching the obstacle or a wall, learning/step_reward per control period (0
and 0 as shipped). ``terminated`` on success or collision, and on a timeout when learning/timeout_terminal
is set (as shipped: the trainer gives a timeout the value 0); ``truncated`` on a timeout (sim.yaml's
max_steps control periods). ``reset(seed=S)`` starts the trainer's scenario stream of seed S: episode e
(0, 1, ... counted by the resets since) is ``ScenarioGenerator(streamSeed(S, e, kStreamScenario)).next()``,
the full-task scenario the C++ trainer draws for episode e; without a seed the stream goes on (from
train.yaml's seed when the env was never seeded). With ``scenarios=FILE`` the episodes cycle through the
file's scenarios in order instead (``reset(seed=...)`` goes back to the first);
``reset(options={"scenario": DICT or Scenario})`` places one given scenario, ``{"index": i}`` the file's i-th.

A step is one control period (``sim.yaml`` control_period, 0.2 s) by default: the robot's own command rate,
what any Gymnasium agent expects (one action, one observation). ``decisions=True`` makes a step one decision
of the trainer instead: the action is held, period after period, while the paper's state does not change
(train.yaml's learning/repeat_until_change, repeat_scope, max_repeat); the reward is then the sum over the
periods (info["periods"] of them), exactly the trainer's transition.

``render()``: with ``render_mode="rgb_array"`` the camera image, with ``render_mode="top_view"`` the field
seen from above (robot, target, obstacle and the front sonar beams; ``top_view_size`` pixels square).
"""
from __future__ import annotations

import os
from typing import Any, Optional

import gymnasium
import numpy as np
from gymnasium import spaces

from yamabico_rl import _core

ENV_ID = "yamabico_rl/YamabicoReach-v0"
OBSERVATIONS = ("paper", "raw", "image")
OUTCOMES = {-1: "running", 0: "success", 1: "collision", 2: "timeout"}
RAW_FIELDS = ("range_0", "range_1", "range_2", "range_3", "range_4", "range_5", "range_6",
              "visible", "cx", "cy", "size", "area")


def share_dir() -> str:
    """The package's share directory (config/ lives there): the install space's, else the source tree."""
    here = os.path.dirname(os.path.abspath(_core.__file__))  # <prefix>/lib/python3/dist-packages/yamabico_rl
    share = os.path.normpath(os.path.join(here, "..", "..", "..", "..", "share", "yamabico_rl"))
    if os.path.isfile(os.path.join(share, "config", "sim.yaml")):
        return share
    return _core.SOURCE_DIR


def default_config_dir() -> str:
    return os.path.join(share_dir(), "config")


def tools_dir() -> str:
    """Where the package's programs (yamabico_train, yamabico_evaluate, ...) are."""
    if os.environ.get("YAMABICO_BIN"):
        return os.environ["YAMABICO_BIN"]
    here = os.path.dirname(os.path.abspath(_core.__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "yamabico_rl"))


def _as_scenario(s: Any) -> "_core.Scenario":
    if isinstance(s, _core.Scenario):
        return s
    if isinstance(s, dict):
        unknown = set(s) - {"robot", "target", "obstacle"}
        if unknown:
            raise ValueError(f"unknown scenario keys {sorted(unknown)} (robot, target, obstacle)")
        if "robot" not in s or "target" not in s:
            raise ValueError("a scenario needs robot: [x, y, theta] and target: [x, y]")
        return _core.Scenario(list(s["robot"]), list(s["target"]), s.get("obstacle"))
    raise TypeError(f"a scenario is a dict or a yamabico_rl._core.Scenario, not {type(s).__name__}")


class YamabicoReachEnv(gymnasium.Env):
    """See the module documentation."""

    metadata = {"render_modes": ["rgb_array", "top_view"], "render_fps": 5}

    def __init__(self, observation: str = "paper", config_dir: Optional[str] = None,
                 scenarios: Optional[str] = None, map: Optional[str] = None, policy: Optional[str] = None,
                 decisions: bool = False, render_mode: Optional[str] = None, top_view_size: int = 400):
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {', '.join(repr(o) for o in OBSERVATIONS)}, not {observation!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'top_view', not {render_mode!r}")
        if not isinstance(decisions, bool):
            raise TypeError("decisions is True or False")
        if not isinstance(top_view_size, int) or not 32 <= top_view_size <= 4096:
            raise ValueError("top_view_size must be an int in 32..4096")
        self.observation_mode = observation
        self.render_mode = render_mode
        self.top_view_size = top_view_size
        self.config_dir = config_dir or default_config_dir()
        if not os.path.isdir(self.config_dir):
            raise FileNotFoundError(f"config_dir {self.config_dir!r} is not a directory")
        self.config = _core.Config(self.config_dir, map or "", policy or "")
        self._core = _core.EnvCore(self.config, decisions)
        self.decisions = decisions
        self._scenarios = None
        if scenarios is not None:
            self._scenarios = _core.load_scenarios(os.fspath(scenarios), self.config)
            if not self._scenarios:
                raise ValueError(f"{scenarios}: no scenarios")
        learn = self.config.learn
        self._mask = np.asarray(learn.action_mask(), dtype=np.int8)
        self._timeout_terminal = bool(learn.timeout_terminal)
        self._stream_seed = int(self.config.seed)
        self._episode = 0
        self.scenario = None

        self.action_space = spaces.Discrete(_core.NUM_ACTIONS)
        raw_low = np.zeros(_core.RAW_SIZE, dtype=np.float32)
        raw_high = np.ones(_core.RAW_SIZE, dtype=np.float32)
        raw_high[:_core.FRONT_SONARS] = self.config.max_range
        raw = spaces.Box(raw_low, raw_high, dtype=np.float32)
        if observation == "paper":
            self.observation_space = spaces.Discrete(self.config.states)
        elif observation == "raw":
            self.observation_space = raw
        else:
            shape = (self.config.camera_height, self.config.camera_width, 3)
            self.observation_space = spaces.Dict({
                "raw": raw, "image": spaces.Box(0, 255, shape, dtype=np.uint8)})

    # --- the Gymnasium contract ------------------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise ValueError(f"seed must be a non-negative int, not {seed!r}")
            seed = int(seed)
            self._stream_seed = seed
            self._episode = 0
        super().reset(seed=seed)  # self.np_random, for agents that use it; the scenarios have their own stream
        options = options or {}
        unknown = set(options) - {"scenario", "index"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)} (scenario, index)")
        e = self._episode
        if "scenario" in options:
            scenario = _as_scenario(options["scenario"])
        elif "index" in options:
            if self._scenarios is None:
                raise ValueError("options['index'] needs scenarios=FILE")
            i = options["index"]
            if not isinstance(i, (int, np.integer)) or not 0 <= i < len(self._scenarios):
                raise IndexError(f"scenario index {i!r} is outside 0..{len(self._scenarios) - 1}")
            scenario = self._scenarios[int(i)]
        elif self._scenarios is not None:
            scenario = self._scenarios[e % len(self._scenarios)]
        else:
            scenario = _core.trainer_scenario(self.config, self._stream_seed, e)
        self._core.reset(scenario, _core.stream_seed(self._stream_seed, e, _core.STREAM_NOISE))
        self._episode = e + 1
        self.scenario = scenario
        return self._observation(), self._info("running", 0)

    def step(self, action):
        if isinstance(action, np.ndarray):
            if action.shape != () or not np.issubdtype(action.dtype, np.integer):
                raise ValueError(f"the action is one int in 0..8, not an array {action.shape} of {action.dtype}")
            action = int(action)
        elif isinstance(action, (bool, np.bool_)) or not isinstance(action, (int, np.integer)):
            raise ValueError(f"the action is an int in 0..8, not {action!r}")
        if not 0 <= action < _core.NUM_ACTIONS:
            raise ValueError(f"action {action} is outside 0..8")
        if not self._core.running:
            raise RuntimeError("the episode is over (or never started): call reset() first")
        reward, code, periods = self._core.step(int(action))
        outcome = OUTCOMES[code]
        timeout = code == 2
        terminated = code == 0 or code == 1 or (timeout and self._timeout_terminal)
        return self._observation(), float(reward), terminated, timeout, self._info(outcome, periods)

    def render(self):
        if self.render_mode == "rgb_array":
            return self._core.image()
        if self.render_mode == "top_view":
            return self._core.top_view(self.top_view_size)
        return None

    # --- helpers -----------------------------------------------------------------------------------------

    def _observation(self):
        if self.observation_mode == "paper":
            return self._core.state
        if self.observation_mode == "raw":
            return self._core.raw()
        return {"raw": self._core.raw(), "image": self._core.image()}

    def _info(self, outcome: str, periods: int) -> dict:
        c = self._core
        return {"action_mask": self._mask.copy(), "outcome": outcome, "state": c.state,
                "vision_state": c.vision, "sonar_state": c.sonar, "steps": c.steps, "periods": periods}

    def camera_image(self) -> np.ndarray:
        """The camera image (RGB) of the last observation, whatever the render mode."""
        return self._core.image()

    def top_view(self, size: Optional[int] = None) -> np.ndarray:
        """The field from above (RGB), whatever the render mode."""
        return self._core.top_view(size or self.top_view_size)

    def observation_details(self) -> dict:
        """Everything the perception found in the last observation (states, zone, ranges, detection)."""
        return self._core.observation()


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="yamabico_rl.gym:YamabicoReachEnv")
