"""experiments/marl.py's library configurations: BenchMARL's (ExperimentConfig, the
algorithm's config, the MLPs) and SB3 PPO's arguments at their defaults, the driver's budget
and collection in them, the ``--set`` settings applied and coerced to the defaults' types, and
checked before anything runs (BadInput); the libraries kept quiet on stderr."""

from __future__ import annotations

import dataclasses
import importlib
import os
from typing import Any

from marl_common import BENCHMARL_CONFIGS, DRIVER_KEYS, PRESET, SB3, BadInput
from marl_plan import Plan


def resolve_class(text: str, what: str) -> type:
    """A class from its dotted name (torch.nn.ReLU)."""
    module, _, name = text.rpartition(".")
    try:
        got = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError, ValueError):
        raise BadInput("%s: %r is not an importable class" % (what, text)) from None
    if not isinstance(got, type):
        raise BadInput("%s: %r is not a class" % (what, text))
    return got


def coerce(value: Any, default: Any, what: str) -> Any:
    """`value` in the type of `default` (a setting's library default), or BadInput."""
    if default is None and isinstance(value, str) and what.split("=")[0].endswith("_class"):
        return resolve_class(value, what)  # norm_class = null by default
    if default is None or dataclasses.is_dataclass(default):
        return value
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise BadInput("%s: expected true or false, got %r" % (what, value))
        return value
    if isinstance(default, type):
        if not isinstance(value, str):
            raise BadInput("%s: expected a dotted class name, got %r" % (what, value))
        return resolve_class(value, what)
    if isinstance(default, int):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            raise BadInput("%s: expected an integer, got %r" % (what, value))
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise BadInput("%s: expected a number, got %r" % (what, value))
        return float(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise BadInput("%s: expected a string, got %r" % (what, value))
        return value
    if isinstance(default, (list, tuple)):
        if not isinstance(value, list):
            raise BadInput("%s: expected a JSON list, got %r" % (what, value))
        return value
    if isinstance(default, dict):
        if not isinstance(value, dict):
            raise BadInput("%s: expected a JSON object, got %r" % (what, value))
        return value
    return value


# -- validation of the settings against the libraries -------------------------------------------


def benchmarl_defaults(algo: str) -> dict[str, Any]:
    """{section: config object} of a BenchMARL algorithm, from the package's yaml files."""
    from benchmarl import algorithms
    from benchmarl.experiment import ExperimentConfig
    from benchmarl.models.mlp import MlpConfig

    cls = getattr(algorithms, BENCHMARL_CONFIGS[algo])
    return {
        "experiment": ExperimentConfig.get_from_yaml(),
        "algorithm": cls.get_from_yaml(),
        "model": MlpConfig.get_from_yaml(),
        "critic_model": MlpConfig.get_from_yaml(),
    }


def sb3_defaults(plan: Plan) -> dict[str, Any]:
    """SB3 PPO's arguments at their defaults, with the driver's budget-shaping ones."""
    import inspect

    from stable_baselines3 import PPO

    sig = inspect.signature(PPO.__init__)
    skip = {"self", "policy", "env", "seed", "device", "verbose", "_init_setup_model"}
    out: dict[str, Any] = {
        k: v.default
        for k, v in sig.parameters.items()
        if k not in skip and v.default is not inspect.Parameter.empty
    }
    out["n_steps"] = plan.horizon - 1  # one episode of each copy per rollout
    out["copies"] = plan.trials
    out["net_arch"] = None  # SB3's default MLP (64, 64) for actor and critic
    if plan.smoke:
        out.update(batch_size=4 * (plan.horizon - 1), n_epochs=2)
    return out


def benchmarl_budget(plan: Plan, cfg: Any, folder: str | None) -> None:
    """The driver's ExperimentConfig settings: the budget, the collection, no evaluation, no
    loggers, CPU, the save folder."""
    n, steps = plan.trials, plan.horizon - 1
    cfg.sampling_device = cfg.train_device = cfg.buffer_device = "cpu"
    cfg.max_n_frames = plan.frames()
    cfg.max_n_iters = None
    cfg.on_policy_n_envs_per_worker = cfg.off_policy_n_envs_per_worker = n
    per_batch = n * steps * (2 if plan.smoke else 1)
    cfg.on_policy_collected_frames_per_batch = cfg.off_policy_collected_frames_per_batch = per_batch
    cfg.evaluation = False  # it would fly training trials; fwuav.evaluate flies held-out ones
    cfg.evaluation_episodes = 1  # the size of BenchMARL's test env (built for its specs)
    cfg.render = False
    cfg.loggers = []
    cfg.create_json = False
    cfg.checkpoint_interval = 0
    cfg.checkpoint_at_end = False
    cfg.save_folder = folder
    if plan.smoke:
        cfg.on_policy_n_minibatch_iters = 2
        cfg.on_policy_minibatch_size = per_batch
        cfg.off_policy_n_optimizer_steps = 4
        cfg.off_policy_train_batch_size = 32


def apply_settings(plan: Plan, algo: str, sections: dict[str, Any]) -> None:
    """The --set settings of `algo` applied to its config objects / dict (BadInput if a key is
    unknown or a value of the wrong type)."""
    for s in plan.settings:
        if s.algorithm not in (None, algo) or s.section == "env":
            continue
        if s.section not in sections:
            continue
        target = sections[s.section]
        what = "--set %s" % s.text
        if isinstance(target, dict):
            if s.key not in target:
                raise BadInput("%s: %s has no key %r" % (what, algo, s.key))
            target[s.key] = coerce(s.value, target[s.key], what)
            continue
        names = {f.name for f in dataclasses.fields(target)}
        if s.key not in names:
            raise BadInput("%s: %s's %s config has no key %r" % (what, algo, s.section, s.key))
        if s.section == "experiment" and s.key in DRIVER_KEYS:
            raise BadInput("%s: %s is set by the driver" % (what, s.key))
        setattr(target, s.key, coerce(s.value, getattr(target, s.key), what))


def check_settings(plan: Plan) -> None:
    """Every --set applies to at least one selected algorithm and is valid for each it applies
    to (BadInput otherwise); the collection divides into the envs."""
    selected = plan.algorithms
    bench = [a for a in selected if a in BENCHMARL_CONFIGS]
    for s in plan.settings:
        algos = [s.algorithm] if s.algorithm else selected
        if s.algorithm and s.algorithm not in selected:
            raise BadInput("--set %s: %s is not in --algorithms" % (s.text, s.algorithm))
        if s.section == "sb3" and SB3 not in algos:
            raise BadInput("--set %s: sb3 keys apply to sb3-ppo, which is not selected" % s.text)
        if s.section in ("experiment", "algorithm", "model", "critic_model"):
            if not [a for a in algos if a in BENCHMARL_CONFIGS]:
                raise BadInput(
                    "--set %s: %s keys apply to the BenchMARL algorithms (%s), none selected"
                    % (s.text, s.section, ", ".join(BENCHMARL_CONFIGS))
                )
    for s in plan.settings:  # algorithm keys: in every selected algorithm they apply to
        if s.section == "algorithm" and s.algorithm is None:
            lacking = [
                a
                for a in bench
                if s.key not in {f.name for f in dataclasses.fields(_algorithm_cls(a))}
            ]
            if lacking:
                raise BadInput(
                    "--set %s: %s has no algorithm key %r (prefix the setting with ALGO:)"
                    % (s.text, lacking[0], s.key)
                )
    for algo in bench:
        sections = benchmarl_defaults(algo)
        benchmarl_budget(plan, sections["experiment"], None)
        apply_settings(plan, algo, sections)
        cfg = sections["experiment"]
        for policy in ("on", "off"):
            per = getattr(cfg, "%s_policy_collected_frames_per_batch" % policy)
            envs = getattr(cfg, "%s_policy_n_envs_per_worker" % policy)
            if envs < 1 or per < 1 or per % envs:
                raise BadInput(
                    "%s: %s_policy_collected_frames_per_batch = %d is not a multiple of "
                    "%s_policy_n_envs_per_worker = %d" % (algo, policy, per, policy, envs)
                )
    if SB3 in selected:
        apply_settings(plan, SB3, {"sb3": sb3_defaults(plan)})
    for algo in selected:
        env = plan.env_overrides(algo)
        try:
            import fwuav

            fwuav._core.load_config(None, PRESET, ["%s=%s" % kv for kv in env.items()])
        except ValueError as exc:
            raise BadInput("%s: %s" % (algo, str(exc).splitlines()[0])) from None


def _algorithm_cls(algo: str) -> Any:
    from benchmarl import algorithms

    return getattr(algorithms, BENCHMARL_CONFIGS[algo])


def quiet_libraries() -> None:
    """No tqdm bars, deprecation warnings or INFO lines from the libraries on stderr (called
    again after their imports: torchrl installs warning filters of its own)."""
    import logging
    import warnings

    os.environ.setdefault("TQDM_DISABLE", "1")
    os.environ.setdefault("RL_LOGGING_LEVEL", "WARNING")
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    logging.getLogger("torchrl").setLevel(logging.WARNING)
