"""An environment for learned soaring policies (docs/python.md#the-environment).

``SoaringEnv`` follows the Gymnasium API (``reset(seed=...) -> obs, info``,
``step(action) -> obs, reward, terminated, truncated, info``,
``action_space``, ``observation_space``) without requiring gymnasium; if
gymnasium is importable it is the base class and the environment is
registered as ``soaring/Soaring-v0``. ``SoaringVectorEnv`` flies several
gliders in one field at once (the study's gliders of a field), with arrays
of actions, rewards and flags.

One step is one decision interval (0.5 s for the paper's glider). The glider
is the study's: glider ``g`` of field ``k`` starts at
``initial_state(dynamics, box, field_seed(seed, k), g)`` in the study's field
``k`` (``soaring.field_seed``), so a policy is compared with the study's
gliders on the same fields and starts, by the same statistic
(``evaluate``: the least-squares slope of altitude over a window).

Action: ``Discrete(3)`` for the Glider, the bank move ``action - 1`` (-1, 0,
+1 steps); ``Discrete(9)`` for the Sailplane, the move code ``action - 4 =
b + 3 l`` (bank move ``b = action % 3 - 1``, lift-coefficient move
``l = action // 3 - 1``). A move that would leave a control's range holds
that control (as the study's random glider does).

Observation (``float32``, SI; names in ``env.observation_names``): what the
partial-information glider knows,

- its own state: ground velocity ``u_x, u_y, u_z`` [m/s], ``bank_deg``,
  ``lift_coefficient``, ``airspeed`` [m/s];
- its last ``history`` samples of the wind, newest first (sample 0 is the
  current instant, then one every sample interval): ``s{j}_dx, s{j}_dy,
  s{j}_dz`` [m], the sample's position relative to the glider, and
  ``s{j}_wx, s{j}_wy, s{j}_wz`` [m/s], the wind it measured there (early in
  an episode the oldest sample is repeated);
- optionally, for each of ``gp_points`` (forward, left, up offsets [m] in
  the frame of the horizontal ground velocity), the Gaussian process's
  predicted mean wind ``gp{p}_mean_x, _y, _z`` [m/s] and variance
  ``gp{p}_var`` [m^2/s^2] there, at the time the glider would reach it at its
  current ground speed. The GP is the partial-information glider's
  (``memory_samples`` samples, the Kolmogorov kernel table of the study).

Reward: the energy gain over the decision interval, the change of the energy
height ``V^2 / (2 g) + z`` [m] (``info["energy"]``). Episodes last
``episode_seconds``; ``truncated`` is then set (``terminated`` is never: the
model has no ground).

Baselines (``policy(obs) -> action``, reading the environment's state):
``RandomPolicy(env)`` (the study's random glider), ``MctsPolicy(env,
"partial")`` and ``MctsPolicy(env, "full")`` (the study's MCTS gliders with
the partial-information GP memory and with full information).
"""

import math

import numpy as np

from . import _soaring
from . import spaces as _spaces
from . import glider_climb_rate

try:  # gymnasium is optional
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None

if _gym is not None:  # pragma: no cover
    _EnvBase = _gym.Env
    _Discrete = _gym.spaces.Discrete
    _Box = _gym.spaces.Box
    _MultiDiscrete = _gym.spaces.MultiDiscrete
else:
    _EnvBase = object
    _Discrete = _spaces.Discrete
    _Box = _spaces.Box
    _MultiDiscrete = _spaces.MultiDiscrete

__all__ = [
    "SoaringEnv",
    "SoaringVectorEnv",
    "BaselinePolicy",
    "RandomPolicy",
    "MctsPolicy",
    "evaluate",
    "observation_names",
]


# The longest episode (s): the flight keeps every row and, for the
# environment's baselines, every sample of an episode (~200 bytes a second
# per glider: 0.2 GB per glider at the cap).
MAX_EPISODE_SECONDS = 1e6
# The study's bounds of its fields and gliders per field (StudyConfig).
MAX_FIELDS = 1000000
MAX_GLIDERS = 100000


def _invalid(parameter, message):
    """soaring.InvalidArgument with `message` (one line) naming `parameter`."""
    error = _soaring.InvalidArgument(message)
    error.parameter = parameter
    return error


def _value_text(value):
    text = " ".join(repr(value).split())
    return text if len(text) <= 120 else text[:120] + "..."


def _integer(owner, parameter, value, lo, hi):
    """`value` as an int: an integer (int, NumPy integer; not a bool) in [lo, hi]."""
    if (isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer))
            or not lo <= value <= hi):
        raise _invalid(parameter, f"soaring: invalid {owner} {parameter} = {_value_text(value)} "
                                  f"(allowed: an integer in [{lo}, {hi}])")
    return int(value)


def _of_type(owner, parameter, value, cls):
    """`value` if None or an instance of `cls`."""
    if value is not None and not isinstance(value, cls):
        raise _invalid(parameter, f"soaring: invalid {owner} {parameter} = {_value_text(value)} "
                                  f"(allowed: None or a {cls.__name__})")
    return value


def _spec(env_id, entry_point, max_episode_steps, kwargs):
    """The environment's spec: gymnasium's EnvSpec if gymnasium is importable,
    else an object with the same fields (id, entry_point, max_episode_steps,
    kwargs)."""
    if _gym is not None:  # pragma: no cover - depends on the machine
        return _gym.envs.registration.EnvSpec(id=env_id, entry_point=entry_point,
                                              max_episode_steps=max_episode_steps, kwargs=kwargs)
    import types
    return types.SimpleNamespace(id=env_id, entry_point=entry_point,
                                 max_episode_steps=max_episode_steps, kwargs=dict(kwargs))


def observation_names(history=8, gp_points=0):
    """The names of the observation's entries, in order."""
    names = ["u_x", "u_y", "u_z", "bank_deg", "lift_coefficient", "airspeed"]
    for j in range(history):
        names += [f"s{j}_{c}" for c in ("dx", "dy", "dz", "wx", "wy", "wz")]
    for p in range(gp_points):
        names += [f"gp{p}_mean_x", f"gp{p}_mean_y", f"gp{p}_mean_z", f"gp{p}_var"]
    return names


class _Core:
    """What SoaringEnv and SoaringVectorEnv share: the configuration, the
    field and glider choice, and the C++ core."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, *, wind=None, dynamics=None, episode_seconds=100.0, fields=10, seed=1,
                 gliders_per_field=20, history=8, memory_samples=40, gp_points=(), planner=None,
                 flight=None, initial="paper", num_gliders=1):
        owner = type(self).__name__
        wind = _of_type(owner, "wind", wind, _soaring.WindParams)
        self.wind_params = _soaring.WindParams() if wind is None else wind.copy()
        self.wind_params.validate()
        self.dynamics = _soaring.Glider() if dynamics is None else dynamics
        planner = _of_type(owner, "planner", planner, _soaring.MctsParams)
        self.planner = _soaring.MctsParams() if planner is None else planner
        flight = _of_type(owner, "flight", flight, _soaring.FlightParams)
        self.flight_params = _soaring.FlightParams() if flight is None else flight
        self.study_seed = _integer(owner, "seed", seed, 0, 2**64 - 1)
        if isinstance(fields, (int, np.integer)) and not isinstance(fields, (bool, np.bool_)):
            if not 1 <= fields <= MAX_FIELDS:
                raise _invalid("fields", f"fields: expected a count in [1, {MAX_FIELDS}] or a list "
                                         f"of field indices, got {_value_text(fields)}")
            self.fields = range(int(fields))
        else:
            if isinstance(fields, (str, bytes)) or not hasattr(fields, "__iter__"):
                raise _invalid("fields", f"fields: expected a count in [1, {MAX_FIELDS}] or a list "
                                         f"of field indices, got {_value_text(fields)}")
            self.fields = [_integer(owner, "fields item", k, 0, 2**64 - 1) for k in fields]
            if not self.fields:
                raise _invalid("fields", "fields: expected a non-empty list of field indices >= 0")
        self.gliders_per_field = _integer(owner, "gliders_per_field", gliders_per_field, 1,
                                          MAX_GLIDERS)
        self.num_gliders = _integer(owner, "num_gliders", num_gliders, 1, self.gliders_per_field)
        try:
            gp = np.asarray(gp_points, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise _invalid("gp_points", f"soaring: invalid {owner} gp_points = "
                                        f"{_value_text(gp_points)} (allowed: offsets of shape "
                                        "(P, 3) [m])") from None
        if gp.size > 0 and gp.shape != (3,) and (gp.ndim != 2 or gp.shape[1] != 3):
            raise _invalid("gp_points", f"soaring: invalid {owner} gp_points = "
                                        f"{_value_text(gp_points)} (allowed: offsets of shape "
                                        "(P, 3) [m])")
        gp = gp.reshape(-1, 3)
        self.gp_points = gp
        self.history = _integer(owner, "history", history, -2**31, 2**31 - 1)
        self.memory_samples = _integer(owner, "memory_samples", memory_samples, -2**31, 2**31 - 1)
        self.core = _soaring.EnvCore(
            self.wind_params, self.dynamics, flight=self.flight_params, history=self.history,
            memory_samples=self.memory_samples, gp_points=gp, planner=self.planner,
            initial=initial)
        interval = self.core.decision_interval
        number = (isinstance(episode_seconds, (int, float, np.integer, np.floating))
                  and not isinstance(episode_seconds, (bool, np.bool_)))
        try:
            steps = float(episode_seconds) / interval if number else math.nan
        except OverflowError:  # an int beyond the floats
            steps = math.inf
        if not (math.isfinite(steps) and steps >= 1 and abs(steps - round(steps)) < 1e-9
                and episode_seconds <= MAX_EPISODE_SECONDS):
            raise _invalid(
                "episode_seconds",
                f"episode_seconds: expected a positive multiple of the decision interval {interval} s, "
                f"at most {MAX_EPISODE_SECONDS:g} s, got {_value_text(episode_seconds)}")
        self.episode_seconds = float(episode_seconds)
        self.episode_steps = int(round(steps))
        self.observation_names = observation_names(self.history, len(gp))
        moves = self.core.all_moves
        self.move_offset = int(min(moves))
        self._moves = len(moves)
        self._np_random = None
        self.field = None
        self.field_seed_value = None
        self.glider_ids = None
        self._energy = None
        self._steps = 0

    # ---- Gymnasium plumbing ----

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass

    def render(self):
        return None

    # ---- the episode ----

    def obs_index(self, name):
        """Index of an observation entry by name (see observation_names)."""
        return self.observation_names.index(name)

    def _choose(self, seed, options):
        owner = type(self).__name__
        if seed is not None:
            seed = _integer(owner, "reset seed", seed, 0, 2**128 - 1)
            self._np_random = np.random.default_rng(seed)
            self.action_space.seed(int(np.random.default_rng(seed).integers(2**31)))
        if options is None:
            options = {}
        if not isinstance(options, dict) or any(key not in ("field", "glider", "gliders")
                                                for key in options):
            raise _invalid("options", f"soaring: invalid {owner} reset options = "
                                      f"{_value_text(options)} (allowed: None or a dict of "
                                      "'field', 'glider' or 'gliders')")
        rng = self.np_random
        top = 2**64 - 1
        if "field" in options:
            k = _integer(owner, "reset options field", options["field"], 0, top)
        else:
            k = int(self.fields[int(rng.integers(len(self.fields)))])
        if "gliders" in options:
            gliders = options["gliders"]
            if isinstance(gliders, (str, bytes, dict)) or not hasattr(gliders, "__iter__"):
                raise _invalid("options", f"soaring: invalid {owner} reset options gliders = "
                                          f"{_value_text(gliders)} (allowed: a list of glider "
                                          "indices)")
            ids = [_integer(owner, "reset options gliders item", g, 0, top) for g in gliders]
        elif "glider" in options:
            ids = [_integer(owner, "reset options glider", options["glider"], 0, top)]
        elif self.num_gliders == 1:
            ids = [int(rng.integers(self.gliders_per_field))]
        else:
            ids = [int(g) for g in np.sort(rng.choice(self.gliders_per_field, self.num_gliders, replace=False))]
        if len(ids) != self.num_gliders or min(ids) < 0:
            raise _invalid("options", f"reset options: expected {self.num_gliders} glider indices "
                                      f">= 0, got {ids}")
        return k, ids

    def _reset_core(self, seed, options):
        k, ids = self._choose(seed, options)
        self.field = k
        self.field_seed_value = _soaring.field_seed(self.study_seed, k)
        self.glider_ids = ids
        self.core.reset(self.field_seed_value, ids)
        self._energy = self.core.energies()
        self._steps = 0

    def _moves_of(self, actions):
        return [int(a) + self.move_offset for a in actions]

    def _step_core(self, actions):
        if self._energy is None:
            raise RuntimeError("step() before reset()")
        if self._steps >= self.episode_steps:
            raise RuntimeError("the episode has ended (truncated): call reset()")
        self.core.step(self._moves_of(actions))
        self._steps += 1
        energy = self.core.energies()
        reward = energy - self._energy
        self._energy = energy
        truncated = self._steps >= self.episode_steps
        return reward, truncated

    def _info(self):
        return {
            "t": self.core.time,
            "decision": self.core.decision,
            "field": self.field,
            "field_seed": self.field_seed_value,
            "energy": self._energy.copy(),
            "z": self.core.altitudes(),
            "position": self.core.positions(),
        }

    def track(self, g=0):
        """Glider g's recorded rows so far (FLIGHT_ROW_DTYPE, SI)."""
        return self.core.track(g)

    def climb_rate(self, t0, t1, g=0):
        """The study's climb rate of glider g over [t0, t1] s of this episode."""
        return glider_climb_rate(self.core.track(g), t0, t1, self.flight_params.record_interval)


class SoaringEnv(_Core, _EnvBase):
    """One glider of the study in one of its fields (Gymnasium API).

    Keyword arguments: ``wind`` (WindParams: n, box, sigma, tau_c; its seed is
    replaced by the field's), ``dynamics`` (Glider(), Sailplane() or a registered model's name),
    ``episode_seconds`` (100), ``fields`` (a count, fields 0..count-1, or a
    list of field indices), ``seed`` (the study's seed of the field seeds, 1),
    ``gliders_per_field`` (the glider indices drawn from, 20), ``history``
    (samples in the observation, 8), ``memory_samples`` (GP window M, 40; 0
    disables the GP and the partial-information baseline), ``gp_points`` ((P, 3)
    offsets [m]), ``planner`` (MctsParams of the MCTS baselines and the GP's
    kernel table), ``flight`` (FlightParams), ``initial`` ("paper").

    ``reset(seed=s)`` seeds the environment's generator, which then draws the
    field and the glider (a given seed gives the same episode);
    ``reset(options={"field": k, "glider": g})`` picks them.
    """

    def __init__(self, **kwargs):
        if kwargs.get("num_gliders", 1) != 1:
            raise _invalid("num_gliders",
                           "SoaringEnv flies one glider; use SoaringVectorEnv for several")
        _Core.__init__(self, **kwargs)
        self.spec = _spec("soaring/Soaring-v0", "soaring.env:SoaringEnv", self.episode_steps,
                          kwargs)
        self.action_space = _Discrete(self._moves)
        n = len(self.observation_names)
        self.observation_space = _Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        self._reset_core(seed, options)
        info = self._info()
        info["glider"] = self.glider_ids[0]
        return self._obs(), self._scalar_info(info)

    def step(self, action):
        # The actions step() takes are those action_space.contains() holds.
        if not self.action_space.contains(action):
            raise _invalid("action", f"step action: expected an element of {self.action_space!r} "
                                     f"(an integer in 0..{self._moves - 1}), got "
                                     f"{_value_text(action)}")
        reward, truncated = self._step_core([int(action)])
        info = self._scalar_info(self._info())
        info["glider"] = self.glider_ids[0]
        return self._obs(), float(reward[0]), False, bool(truncated), info

    def _obs(self):
        return self.core.observation()[0].astype(np.float32)

    @staticmethod
    def _scalar_info(info):
        info["energy"] = float(info["energy"][0])
        info["z"] = float(info["z"][0])
        info["position"] = info["position"][0]
        return info


class SoaringVectorEnv(_Core):
    """``num_gliders`` gliders of the study in one field, stepped together.

    ``reset(seed=None, options=None) -> obs (G, D), info``; ``options``
    ``{"field": k, "gliders": [g, ...]}``, otherwise the field and G distinct
    gliders are drawn. ``step(actions (G,)) -> obs, rewards (G,), terminated
    (G,), truncated (G,), info``; all gliders end their episode together.
    ``autoreset_mode="next_step"`` (the default, gymnasium's): the step after
    the end resets the batch (a new field and gliders drawn from the
    environment's generator), ignores its actions and returns the first
    observation with zero rewards and no flags; ``"disabled"``: call reset()
    after the end. ``spec`` is the environment's EnvSpec (gymnasium's if it
    is importable). ``single_action_space`` and
    ``single_observation_space`` are one glider's, ``action_space`` and
    ``observation_space`` the batch's (``MultiDiscrete``: for the Glider,
    every entry in 0..2, as gymnasium's vector environments batch Discrete).
    Other keyword arguments as SoaringEnv.
    """

    def __init__(self, num_gliders=4, autoreset_mode="next_step", **kwargs):
        if autoreset_mode not in ("next_step", "disabled"):
            raise _invalid("autoreset_mode", "autoreset_mode: expected 'next_step' or 'disabled', "
                                             f"got {_value_text(autoreset_mode)}")
        _Core.__init__(self, num_gliders=num_gliders, **kwargs)
        self.autoreset_mode = autoreset_mode
        self._autoreset = False
        self.spec = _spec("soaring/SoaringVector-v0", "soaring.env:SoaringVectorEnv",
                          self.episode_steps, dict(kwargs, num_gliders=num_gliders,
                                                   autoreset_mode=autoreset_mode))
        n = len(self.observation_names)
        self.single_action_space = _Discrete(self._moves)
        self.single_observation_space = _Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)
        self.action_space = _MultiDiscrete(np.full(self.num_gliders, self._moves, dtype=np.int64))
        self.observation_space = _Box(-np.inf, np.inf, shape=(self.num_gliders, n), dtype=np.float32)

    @property
    def num_envs(self):
        return self.num_gliders

    def reset(self, *, seed=None, options=None):
        self._reset_core(seed, options)
        self._autoreset = False
        info = self._info()
        info["gliders"] = list(self.glider_ids)
        return self.core.observation().astype(np.float32), info

    def step(self, actions):
        if not self.action_space.contains(actions):
            raise _invalid("actions", f"step actions: expected an element of {self.action_space!r} "
                                      f"({self.num_gliders} integers in 0..{self._moves - 1}), got "
                                      f"{_value_text(actions)}")
        g = self.num_gliders
        if self._autoreset:
            # Next-step autoreset (gymnasium's default for vector
            # environments): the step after the episode's end resets (a new
            # field and gliders from the environment's generator), ignores
            # the actions and returns the first observation, zero rewards and
            # no flags.
            obs, info = self.reset()
            return obs, np.zeros(g), np.zeros(g, dtype=bool), np.zeros(g, dtype=bool), info
        reward, truncated = self._step_core(np.asarray(actions))
        self._autoreset = bool(truncated) and self.autoreset_mode == "next_step"
        info = self._info()
        info["gliders"] = list(self.glider_ids)
        g = self.num_gliders
        return (self.core.observation().astype(np.float32), reward, np.zeros(g, dtype=bool),
                np.full(g, truncated), info)


class _Planned:
    """policy(obs) -> action from the C++ core's planners at the current instant."""

    kind = None

    def __init__(self, env):
        self.env = env.unwrapped

    def __call__(self, obs=None):
        moves = np.asarray(self.env.core.plan(self.kind), dtype=np.int64) - self.env.move_offset
        if isinstance(self.env, SoaringVectorEnv):
            return moves
        return np.int64(moves[0])


class BaselinePolicy(_Planned):
    """The glider of a registered kind (``soaring.glider_kinds()``) as a
    policy: the moves the study's glider of that kind would take from the
    environment's state, with the environment's planner and memory, keyed by
    (field seed, glider) as in the study."""

    def __init__(self, env, kind):
        if kind not in _soaring.glider_kinds():
            raise _invalid("kind", f"BaselinePolicy kind: unknown kind {_value_text(kind)} "
                                   f"(allowed: {', '.join(_soaring.glider_kinds())})")
        super().__init__(env)
        self.kind = kind


class RandomPolicy(_Planned):
    """The study's random glider: uniform moves, keyed by (field seed, glider,
    decision), a control at its limit held (soaring::RandomPolicy)."""

    kind = "random"


class MctsPolicy(_Planned):
    """The study's MCTS glider: ``information="partial"`` plans in the
    Gaussian process of its own samples (the environment's memory M),
    ``"full"`` in the exact conditional mean of the whole field. The planner
    is the environment's ``planner`` (MctsParams), keyed by (field seed,
    glider) as in the study."""

    def __init__(self, env, information="partial"):
        if information not in ("partial", "full"):
            raise _invalid("information", "MctsPolicy information: expected 'partial' or 'full', "
                                          f"got {_value_text(information)}")
        super().__init__(env)
        self.kind = information


def evaluate(env, policy, episodes, t0, t1):
    """Flies ``policy`` (obs -> action) through whole episodes and returns the
    study's statistics: per episode the climb rate (slope of altitude over
    [t0, t1] s) and the energy gain (slope of the energy height), with their
    mean and standard error.

    ``episodes`` is a list of (field, glider) pairs for a SoaringEnv, or of
    (field, [gliders]) pairs for a SoaringVectorEnv. Returns a dict of arrays
    ``climb``, ``energy_gain`` (m/s), ``field``, ``glider`` and the numbers
    ``climb_mean``, ``climb_se``, ``energy_gain_mean``, ``energy_gain_se``.
    """
    base = env.unwrapped
    climb, gain, fields, gliders = [], [], [], []
    vector = isinstance(base, SoaringVectorEnv)
    for k, g in episodes:
        options = {"field": k, "gliders": list(g)} if vector else {"field": k, "glider": g}
        obs, _ = env.reset(options=options)
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(policy(obs))
            done = np.all(terminated) or np.all(truncated)
        ri = base.flight_params.record_interval
        for i, gi in enumerate(base.glider_ids):
            track = base.track(i)
            climb.append(glider_climb_rate(track, t0, t1, ri))
            gain.append(glider_climb_rate(track, t0, t1, ri, column="energy"))
            fields.append(k)
            gliders.append(gi)
    climb = np.asarray(climb)
    gain = np.asarray(gain)
    n = len(climb)
    se = (lambda a: float(a.std(ddof=1) / math.sqrt(n)) if n > 1 else float("nan"))
    return {
        "climb": climb, "energy_gain": gain, "field": np.asarray(fields), "glider": np.asarray(gliders),
        "climb_mean": float(climb.mean()), "climb_se": se(climb),
        "energy_gain_mean": float(gain.mean()), "energy_gain_se": se(gain),
    }


if _gym is not None:  # pragma: no cover
    try:
        _gym.register(id="soaring/Soaring-v0", entry_point="soaring.env:SoaringEnv")
    except Exception:  # already registered
        pass
