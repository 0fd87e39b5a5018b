#!/usr/bin/env python3
"""Tabular Q-learning of bank moves in turbulence (docs/python.md#a-learning-example).

A simple learning agent in soaring.env: the state is a coarse discretisation
of what the glider senses along its path, as in the thermal-soaring
literature (the vertical wind at the glider, its change since the previous
sample, and the bank level); the actions are the bank moves -1, 0, +1; the
reward is the energy gain over each decision interval. It is trained on the
study's fields 0..F-1 with several gliders per field (one Q table shared by
all of them), then its greedy policy's climb rate is compared, on held-out
fields and the same gliders, with the study's random glider and the MCTS
gliders with partial and full information, by the study's statistic (the
slope of altitude over a window).

    python3 examples/python/tabular_q.py [--quick] [--episodes 120] [--png docs/figures/q_learning.png]

Needs the module on the path (PYTHONPATH=build/<preset>/python, or installed)
and NumPy; matplotlib (Debian's python3-matplotlib) for the figure.
"""

import argparse
import json
import os
import platform
import sys
import time

import numpy as np

import soaring
from soaring.env import MctsPolicy, RandomPolicy, SoaringVectorEnv, evaluate

# Bins of the sensed vertical wind w_z [m/s] and of its change since the last
# sample (0.5 s, ~5 m back along the path) [m/s]; bank levels -40..40 deg.
WZ_EDGES = np.array([-0.8, -0.25, 0.25, 0.8])
DWZ_EDGES = np.array([-0.12, -0.03, 0.03, 0.12])
BANK_LEVELS = 9
STATES = (len(WZ_EDGES) + 1) * (len(DWZ_EDGES) + 1) * BANK_LEVELS


class Features:
    """Discrete state of each glider from the environment's observation."""

    def __init__(self, env):
        self.wz0 = env.obs_index("s0_wz")
        self.wz1 = env.obs_index("s1_wz")
        self.bank = env.obs_index("bank_deg")
        self.step = env.dynamics.params.bank_step_deg

    def __call__(self, obs):
        obs = np.atleast_2d(obs)
        wz = obs[:, self.wz0].astype(np.float64)
        dwz = wz - obs[:, self.wz1]
        level = np.clip(np.rint(obs[:, self.bank] / self.step).astype(int) + BANK_LEVELS // 2,
                        0, BANK_LEVELS - 1)
        a = np.digitize(wz, WZ_EDGES)
        b = np.digitize(dwz, DWZ_EDGES)
        return (a * (len(DWZ_EDGES) + 1) + b) * BANK_LEVELS + level


class GreedyPolicy:
    """policy(obs) -> actions of the greedy Q policy (ties broken towards holding)."""

    def __init__(self, q, features):
        self.q = q
        self.features = features

    def __call__(self, obs):
        s = self.features(obs)
        prefer_hold = np.array([0.0, 1e-12, 0.0])
        return np.argmax(self.q[s] + prefer_hold, axis=1)


class ThermalRule:
    """A hand-written policy in the same state space, for reference: bank
    towards 40 deg while the sensed w_z > 0, towards level otherwise."""

    def __init__(self, env):
        self.wz = env.obs_index("s0_wz")
        self.bank = env.obs_index("bank_deg")
        self.step = env.dynamics.params.bank_step_deg

    def __call__(self, obs):
        obs = np.atleast_2d(obs)
        level = np.rint(obs[:, self.bank] / self.step).astype(int)
        want = np.where(obs[:, self.wz] > 0.0, BANK_LEVELS // 2, 0)
        return np.clip(want - level, -1, 1) + 1


def train(env, episodes, rng, alpha=0.05, gamma=0.98, eps_start=0.3, eps_end=0.02, t0=20.0,
          validate=None, every=10):
    """Q-learning with epsilon-greedy exploration; all gliders of a field
    update one shared table. The first episode flies at random and sets the
    initial values to its mean reward / (1 - gamma) (no optimism for actions
    never tried). Returns Q, the training curve (per episode the mean climb
    rate over [t0, end] of the exploring gliders) and the validation curve
    (episode, greedy climb rate) from `validate(q)` every `every` episodes."""
    features = Features(env)
    q = np.zeros((STATES, env.single_action_space.n))
    curve, checks = [], []
    g = env.num_gliders
    for e in range(episodes):
        eps = 1.0 if e == 0 else eps_start + (eps_end - eps_start) * (e - 1) / max(1, episodes - 2)
        obs, _ = env.reset(seed=int(rng.integers(2**31)))
        s = features(obs)
        rewards = []
        done = False
        while not done:
            greedy = np.argmax(q[s], axis=1)
            explore = rng.random(g) < eps
            a = np.where(explore, rng.integers(0, q.shape[1], g), greedy)
            obs, r, _, truncated, _ = env.step(a)
            rewards.append(r)
            s2 = features(obs)
            target = r + gamma * q[s2].max(axis=1)  # truncation is not termination: bootstrap
            np.add.at(q, (s, a), alpha * (target - q[s, a]))
            s = s2
            done = bool(np.all(truncated))
        if e == 0:
            q[:] = np.mean(rewards) / (1.0 - gamma)
        curve.append(float(np.mean([env.climb_rate(t0, env.episode_seconds, i) for i in range(g)])))
        if validate is not None and ((e + 1) % every == 0 or e + 1 == episodes):
            checks.append((e + 1, validate(q)))
    return q, np.asarray(curve), np.asarray(checks)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="a few seconds: tiny field, few episodes (smoke test)")
    ap.add_argument("--episodes", type=int, default=120, help="training episodes (one field each)")
    ap.add_argument("--gliders", type=int, default=10, help="gliders per episode (one field)")
    ap.add_argument("--seconds", type=float, default=120.0, help="episode length [s]")
    ap.add_argument("--t0", type=float, default=40.0, help="start of the climb-rate window [s]")
    ap.add_argument("--n", type=int, default=32, help="Fourier modes per axis")
    ap.add_argument("--tau-c", type=float, default=32.0, help="correlation time [s] (inf: frozen)")
    ap.add_argument("--train-fields", type=int, default=16, help="training fields 0..F-1")
    ap.add_argument("--val-fields", type=int, default=2, help="validation fields 500.. (greedy policy during training)")
    ap.add_argument("--val-gliders", type=int, default=6, help="gliders per validation field")
    ap.add_argument("--test-fields", type=int, default=3, help="held-out test fields 1000..")
    ap.add_argument("--test-gliders", type=int, default=8, help="gliders per held-out test field")
    ap.add_argument("--playouts", type=int, default=10000, help="MCTS playouts per decision (baselines)")
    ap.add_argument("--memory-samples", type=int, default=40,
                    help="partial-information GP memory M (samples)")
    ap.add_argument("--seed", type=int, default=1, help="study seed of the fields; training RNG")
    ap.add_argument("--png", default=None, help="write the learning-curve figure here")
    ap.add_argument("--json", default=None, help="write the numbers here")
    ap.add_argument("--no-mcts", action="store_true", help="skip the MCTS baselines")
    o = ap.parse_args(argv)
    if o.quick:
        o.episodes, o.gliders, o.seconds, o.t0, o.n = 4, 3, 10.0, 2.0, 8
        o.train_fields, o.test_fields, o.test_gliders, o.playouts, o.memory_samples = 2, 1, 2, 50, 10
        o.val_fields, o.val_gliders = 1, 2
    soaring.set_num_threads(1)  # small batches: forking costs more than it saves

    wind = soaring.WindParams(n=o.n, tau_c=o.tau_c)
    planner = soaring.MctsParams(playouts=o.playouts, depth=6 if o.quick else 20)
    common = dict(wind=wind, episode_seconds=o.seconds, seed=o.seed, history=2, planner=planner)
    rng = np.random.default_rng(o.seed)
    started = time.perf_counter()
    train_env = SoaringVectorEnv(num_gliders=o.gliders, fields=o.train_fields, memory_samples=0,
                                 **common)
    # Validation: the greedy policy on fields 500.. (neither trained on nor tested).
    val_fields = list(range(500, 500 + o.val_fields))
    val_env = SoaringVectorEnv(num_gliders=o.val_gliders, fields=val_fields, memory_samples=0,
                               **common)
    val_episodes = [(k, list(range(o.val_gliders))) for k in val_fields]
    feats = Features(val_env)

    def validate(q):
        return evaluate(val_env, GreedyPolicy(q, feats), val_episodes, o.t0, o.seconds)["climb_mean"]

    q, curve, checks = train(train_env, o.episodes, rng, t0=o.t0, validate=validate,
                             every=max(1, o.episodes // 12))
    val_random = evaluate(val_env, RandomPolicy(val_env), val_episodes, o.t0, o.seconds)["climb_mean"]
    train_seconds = time.perf_counter() - started
    print(f"trained {o.episodes} episodes x {o.gliders} gliders x {o.seconds:g} s in {train_seconds:.0f} s",
          file=sys.stderr)

    # Held-out fields, the same gliders for every policy.
    test_fields = list(range(1000, 1000 + o.test_fields))
    gliders = list(range(o.test_gliders))
    test_env = SoaringVectorEnv(num_gliders=o.test_gliders, gliders_per_field=max(20, o.test_gliders),
                                fields=test_fields, memory_samples=o.memory_samples, **common)
    episodes = [(k, gliders) for k in test_fields]
    policies = {
        "Q-learning (greedy)": GreedyPolicy(q, Features(test_env)),
        "random": RandomPolicy(test_env),
        "rule (circle if w_z > 0)": ThermalRule(test_env),
    }
    if not o.no_mcts:
        soaring.set_num_threads(2)  # the planners run in parallel over gliders
        policies["MCTS partial"] = MctsPolicy(test_env, "partial")
        policies["MCTS full"] = MctsPolicy(test_env, "full")
    results = {}
    for name, policy in policies.items():
        t = time.perf_counter()
        r = evaluate(test_env, policy, episodes, o.t0, o.seconds)
        results[name] = r
        print(f"  {name}: {time.perf_counter() - t:.0f} s", file=sys.stderr)
    total = time.perf_counter() - started

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    window = f"[{o.t0:g}, {o.seconds:g}] s"
    print(f"climb rate over {window} on {o.test_fields} held-out fields x {o.test_gliders} gliders "
          f"(N = {o.n}, tau_c = {o.tau_c:g} s), m/s:")
    print(f"{'policy':<26} {'climb':>8} {'SE':>7} {'energy gain':>12}")
    for name, r in results.items():
        print(f"{name:<26} {r['climb_mean']:8.3f} {r['climb_se']:7.3f} {r['energy_gain_mean']:12.3f}")
    late = curve[-max(1, len(curve) // 5):].mean()
    print(f"training: first (random) episode {curve[0]:.3f} m/s, mean of the last fifth {late:.3f} m/s "
          f"(epsilon-greedy); validation (greedy, {o.val_fields} fields x {o.val_gliders} gliders): "
          + ", ".join(f"{int(e)}: {c:.3f}" for e, c in checks) + f"; random there {val_random:.3f}")
    print(f"wall time {total:.0f} s (training and validation {train_seconds:.0f} s) on {cpu}")

    if o.json:
        with open(o.json, "w") as f:
            json.dump({"options": vars(o), "curve": curve.tolist(), "validation": checks.tolist(),
                       "validation_random": val_random,
                       "train_seconds": train_seconds,
                       "total_seconds": total, "cpu": cpu,
                       "results": {k: {"climb_mean": v["climb_mean"], "climb_se": v["climb_se"],
                                       "energy_gain_mean": v["energy_gain_mean"]}
                                   for k, v in results.items()}}, f, indent=1)
    if o.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (ax, bx) = plt.subplots(1, 2, figsize=(9.0, 3.8), dpi=100,
                                     gridspec_kw={"width_ratios": [1.6, 1.0]})
        ep = np.arange(1, len(curve) + 1)
        ax.plot(ep, curve, color="0.8", lw=0.8, label="training fields, epsilon-greedy")
        k = max(1, len(curve) // 10)
        if len(curve) >= k:
            smooth = np.convolve(curve, np.ones(k) / k, mode="valid")
            ax.plot(ep[k - 1:], smooth, color="0.3", lw=1.5, label=f"the same, running mean of {k}")
        if len(checks):
            ax.plot(checks[:, 0], checks[:, 1], "o-", color="C0", ms=4, lw=1,
                    label="validation fields, greedy policy")
        ax.axhline(val_random, color="C3", ls="--", lw=1.2, label="validation fields, random glider")
        ax.set_xlabel("training episode")
        ax.set_ylabel(f"climb rate over [{o.t0:g}, {o.seconds:g}] s [m/s]")
        ax.set_title(f"Tabular Q-learning, N = {o.n}, tau_c = {o.tau_c:g} s", fontsize=10)
        ax.legend(fontsize=7, loc="lower right")
        names = list(results)
        colours = ["C0", "C3", "C4", "C2", "C1"]
        bx.bar(range(len(names)), [results[n]["climb_mean"] for n in names],
               yerr=[results[n]["climb_se"] for n in names], color=colours[:len(names)], capsize=3)
        bx.axhline(0.0, color="k", lw=0.6)
        bx.set_xticks(range(len(names)))
        bx.set_xticklabels([n.replace(" (", "\n(").replace("MCTS ", "MCTS\n") for n in names], fontsize=7)
        bx.set_title(f"test fields: {o.test_fields} x {o.test_gliders} gliders (+- SE)", fontsize=10)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(o.png)), exist_ok=True)
        fig.savefig(o.png)
        print(f"wrote {o.png}", file=sys.stderr)
    return results


if __name__ == "__main__":
    main()
