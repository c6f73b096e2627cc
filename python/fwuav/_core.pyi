"""
fwuav's C++ core (use the fwuav package, not this module)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['CheckpointPolicy', 'Config', 'MAX_EPISODES', 'MAX_STEPS', 'MAX_UAVS', 'NUM_ACTIONS', 'STATE_FEATURES', 'STATE_NEIGHBOURS', 'Session', 'Trial', 'VectorSession', 'action_names', 'action_range', 'config_from_json', 'config_keys', 'cpu_model', 'csv_headers', 'load_config', 'load_scenario', 'measurement_names', 'observation_layout', 'preset_names', 'state_names', 'strategies', 'world_names']
class Config:
    """
    A validated run configuration (as `fwuav config` prints it)
    """
    def __getstate__(self) -> str:
        ...
    def __setstate__(self, arg0: str) -> None:
        ...
    def get(self, arg0: str) -> str:
        ...
    def to_json(self) -> str:
        ...
    def to_toml(self) -> str:
        ...
    def with_overrides(self, overrides: collections.abc.Sequence[str], world: str | None = None) -> Config:
        """
        A copy with the named world (configs/worlds/NAME.toml or a FILE.toml) laid over it, then `key=value` overrides applied, validated
        """
    @property
    def steps(self) -> int:
        ...
class Trial:
    """
    A trial (scenario) the envs fly in every episode
    """
    @property
    def uavs(self) -> int:
        ...
    @property
    def users(self) -> int:
        ...
class Session:
    def __init__(self, config: Config, uavs: typing.SupportsInt | typing.SupportsIndex, scenario: Trial | None, communication: str) -> None:
        ...
    def decide(self, action: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def measurement(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def observe_all(self) -> numpy.typing.NDArray[numpy.float32]:
        ...
    def order(self) -> numpy.typing.NDArray[numpy.int32]:
        ...
    def peek(self, uav: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float32]:
        ...
    def policy_actions(self, name: str) -> numpy.typing.NDArray[numpy.int32]:
        ...
    def reset(self, seed: typing.SupportsInt | typing.SupportsIndex, episode: typing.SupportsInt | typing.SupportsIndex, strategy: str) -> None:
        ...
    def rewards(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def state(self) -> numpy.typing.NDArray[numpy.float32]:
        ...
    def step(self, actions: typing.Annotated[numpy.typing.ArrayLike, numpy.int32]) -> None:
        ...
    def world(self) -> dict[str, typing.Any]:
        ...
    @property
    def current_agent(self) -> int:
        ...
    @property
    def done(self) -> bool:
        ...
    @property
    def episode(self) -> int:
        ...
    @property
    def observation_size(self) -> int:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def state_size(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
    @property
    def t(self) -> int:
        ...
    @property
    def uavs(self) -> int:
        ...
class VectorSession:
    def __init__(self, config: Config, uavs: typing.SupportsInt | typing.SupportsIndex, scenario: Trial | None, num_envs: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def episodes(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    def measurement(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32]]:
        """
        (measurement [fields, N, U], t [N]) of every env now
        """
    def next_episodes(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    def policy_actions(self, name: str) -> numpy.typing.NDArray[numpy.int32]:
        ...
    def reset(self, seed: typing.SupportsInt | typing.SupportsIndex, episodes: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], strategy: str) -> numpy.typing.NDArray[numpy.float32]:
        ...
    def state(self) -> numpy.typing.NDArray[numpy.float32]:
        ...
    def step(self, actions: typing.Annotated[numpy.typing.ArrayLike, numpy.int32]) -> tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.bool], numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32]]:
        """
        (obs, rewards, truncated, final_obs, measurement [fields, N, U], t [N]) of the step
        """
    @property
    def num_envs(self) -> int:
        ...
    @property
    def observation_size(self) -> int:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def started(self) -> bool:
        ...
    @property
    def state_size(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
    @property
    def strategy(self) -> str:
        ...
    @property
    def threads(self) -> int:
        ...
    @property
    def uavs(self) -> int:
        ...
class CheckpointPolicy:
    def __init__(self, path: str) -> None:
        ...
    def act_one(self, uav: typing.SupportsInt | typing.SupportsIndex, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.float32]) -> int:
        ...
    @property
    def config(self) -> Config:
        ...
    @property
    def episodes_done(self) -> int:
        ...
    @property
    def observation_size(self) -> int:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def uavs(self) -> int:
        ...
def action_names() -> list[str]:
    """
    The actions by index (model.md §2)
    """
def action_range() -> str:
    """
    The action range as error messages write it ("0..4")
    """
def config_from_json(arg0: str) -> Config:
    ...
def config_keys() -> list[str]:
    ...
def cpu_model(cpuinfo_text: str | None = None) -> str:
    """
    The CPU model as config.json records it (util/machine.h's CpuModel): this machine's, or that of the given /proc/cpuinfo text
    """
def csv_headers() -> dict[str, str]:
    """
    The headers of episodes.csv, steps.csv, training.csv and sweep.csv, as the CLI writes them
    """
def load_config(path: str | None, preset: str | None, overrides: collections.abc.Sequence[str], world: str | None = None) -> Config:
    ...
def load_scenario(path: str, config: Config) -> Trial:
    ...
def measurement_names() -> list[str]:
    """
    The fields of Session.measurement(), in order (the steps.csv names)
    """
def observation_layout(config: Config) -> tuple[list[str], numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]:
    """
    (names, low, high) of the stacked observation under the configuration's ddqn.action_encoding and ddqn.state_stack (python/layout.h)
    """
def preset_names() -> list[str]:
    ...
def state_names(uavs: typing.SupportsInt | typing.SupportsIndex) -> list[str]:
    """
    The names of Session.state()'s entries: uav_<i>.<feature> per UAV, then t
    """
def strategies() -> list[str]:
    ...
def world_names() -> list[str]:
    ...
MAX_EPISODES: int = 100000000
MAX_STEPS: int = 10000000
MAX_UAVS: int = 10000
NUM_ACTIONS: int = 5
STATE_FEATURES: int = 16
STATE_NEIGHBOURS: int = 6
__version__: str = '0.1.0'
