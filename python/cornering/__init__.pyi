# Types of the package `cornering` (python/cornering/__init__.py and the extension _cornering).
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, Optional, Union

import numpy as np

__version__: str

Numbers = Union[float, Sequence[float], np.ndarray]
# A grid keyword (ymd's beta_deg and steer_deg, gg's speed): numbers, or a str as the CLI's option
# takes it ("A:B:N", "1,2,3"), or a sequence of both.
Grid = Union[str, float, Sequence[Union[float, str]], np.ndarray]

class Error(RuntimeError): ...
class VehicleError(Error): ...
class OptionsError(Error): ...

class NoSteadyState(Error):
    result: Optional[Result]
    def __init__(self, message: str, result: Optional[Result] = ...) -> None: ...

class Vehicle:
    @staticmethod
    def load(path: str) -> Vehicle: ...
    @staticmethod
    def builtin(name: str = ...) -> Vehicle: ...
    @staticmethod
    def builtin_names() -> list[str]: ...
    @staticmethod
    def keys() -> list[str]: ...
    @staticmethod
    def derived_keys() -> list[str]: ...
    def with_(self, **items: Union[float, bool, str]) -> Vehicle: ...
    def set(self, key: str, value: Union[float, bool, str]) -> None: ...
    def get(self, key: str) -> float: ...
    def has_key(self, key: str) -> bool: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def differential(self) -> str: ...

class Result(Mapping[str, np.ndarray]):
    command: str
    units: dict[str, str]
    meanings: dict[str, str]
    types: dict[str, str]
    # set by the commands that have them
    curves: Result
    failures: Result
    plane: str
    notes: dict[str, str]
    complete: bool
    stop: str
    message: str
    steps: int
    response: Optional[dict[str, Any]]
    warning: str
    metrics: Optional[Result]
    def __init__(self, command: str, columns: list[tuple[str, str, str, str, np.ndarray]]) -> None: ...
    def __getitem__(self, name: str) -> np.ndarray: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    @property
    def rows(self) -> int: ...
    def where(self, mask: Any) -> Result: ...
    def to_pandas(self) -> Any: ...

def solve(vehicle: Union[Vehicle, str, None] = ..., *, speed: Optional[Numbers] = ...,
          steer_deg: Optional[Numbers] = ..., radius: Optional[Numbers] = ..., ax: Optional[float] = ...,
          ay: Numbers, vary: Union[str, Sequence[str]] = ..., jobs: int = ..., tyre: str = ...,
          differential: Optional[str] = ..., no_mz2_load_coupling: bool = ..., stability: str = ...,
          kinematics: Optional[str] = ..., max_slip: Optional[float] = ..., max_angle_deg: Optional[float] = ...,
          pitch_transfer: str = ...) -> Result: ...
def sweep(vehicle: Union[Vehicle, str, None] = ..., *, speed: Optional[Numbers] = ...,
          steer_deg: Optional[Numbers] = ..., radius: Optional[Numbers] = ..., ax: Optional[float] = ...,
          ay_max: Optional[float] = ..., vary: Union[str, Sequence[str]] = ..., jobs: int = ..., tyre: str = ...,
          differential: Optional[str] = ..., no_mz2_load_coupling: bool = ..., stability: str = ...,
          kinematics: Optional[str] = ..., max_slip: Optional[float] = ..., max_angle_deg: Optional[float] = ...,
          pitch_transfer: str = ...) -> Result: ...
def metrics(vehicle: Union[Vehicle, str, None] = ..., *, speed: Optional[Numbers] = ...,
            steer_deg: Optional[Numbers] = ..., radius: Optional[Numbers] = ..., ax: Optional[float] = ...,
            ay_max: Optional[float] = ..., at_ay: Numbers = ..., vary: Union[str, Sequence[str]] = ...,
            jobs: int = ..., tyre: str = ..., differential: Optional[str] = ..., no_mz2_load_coupling: bool = ...,
            stability: str = ..., kinematics: Optional[str] = ..., max_slip: Optional[float] = ...,
            max_angle_deg: Optional[float] = ..., pitch_transfer: str = ...) -> Result: ...
def map(vehicle: Union[Vehicle, str, None] = ..., *, steer_deg: Optional[Numbers] = ..., speed: Optional[Numbers] = ...,
        radius: Optional[Numbers] = ..., ay: Optional[Numbers] = ..., ax: Optional[float] = ...,
        no_curves: bool = ..., jobs: int = ...,
        tyre: str = ..., differential: Optional[str] = ..., no_mz2_load_coupling: bool = ...,
        stability: str = ..., kinematics: Optional[str] = ..., max_slip: Optional[float] = ...,
        max_angle_deg: Optional[float] = ..., pitch_transfer: str = ...) -> Result: ...
def simulate(vehicle: Union[Vehicle, str, None] = ..., *, speed: Optional[float] = ..., steer_deg: Optional[float] = ...,
             radius: Optional[float] = ..., ramp_ay: Optional[float] = ..., step_steer_deg: Optional[float] = ...,
             step_time: Optional[float] = ..., step_from_ay: Optional[float] = ..., ay_start: Optional[float] = ...,
             ay_end: Optional[float] = ..., max_time: Optional[float] = ..., output_interval: Optional[float] = ...,
             tyre: str = ..., differential: Optional[str] = ..., no_mz2_load_coupling: bool = ...,
             stability: str = ..., kinematics: Optional[str] = ..., max_slip: Optional[float] = ...,
             max_angle_deg: Optional[float] = ..., pitch_transfer: str = ...) -> Result: ...
def tyre(tir: Optional[str] = ..., *, vehicle: Union[Vehicle, str, None] = ..., axle: Optional[str] = ...,
         fz: Optional[Numbers] = ..., kappa: Optional[Numbers] = ..., alpha_deg: Optional[Numbers] = ...,
         gamma_deg: Optional[Numbers] = ..., vx: Optional[Numbers] = ...,
         combined_slip: Optional[str] = ...) -> Result: ...
def ymd(vehicle: Union[Vehicle, str, None] = ..., *, speed: float, beta_deg: Grid, steer_deg: Grid, trim: bool = ...,
        jobs: int = ..., tyre: str = ..., differential: Optional[str] = ..., no_mz2_load_coupling: bool = ...,
        stability: str = ..., kinematics: Optional[str] = ..., max_slip: Optional[float] = ...,
        max_angle_deg: Optional[float] = ..., pitch_transfer: str = ...) -> Result: ...
def gg(vehicle: Union[Vehicle, str, None] = ..., *, speed: Grid, directions: int = ..., jobs: int = ...,
       tyre: str = ..., differential: Optional[str] = ..., no_mz2_load_coupling: bool = ...,
       stability: str = ..., kinematics: Optional[str] = ..., max_slip: Optional[float] = ...,
       max_angle_deg: Optional[float] = ..., pitch_transfer: str = ...) -> Result: ...
