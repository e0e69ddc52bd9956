"""Type stubs of the compiled module `ridespec._ridespec` (re-exported by `ridespec`)."""

from os import PathLike
from typing import Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
C128 = npt.NDArray[np.complex128]
Path = Union[str, PathLike]
Formulation = Literal["consistent", "paper-as-printed"]

class Error(ValueError):
    """A bad argument, a bad file or a computation that cannot be done; the message names the
    argument, or the file, line, column and key."""

class FullCar:
    """The full car (docs/conventions.md#model): heave, roll, pitch, four wheel hops, a battery
    at (e, f) on the body; corners FR, FL, RR, RL. Options (docs/models.md): payload point
    masses, the battery as a pack on elastic mounts (+3 DoFs: pack_heave, pack_roll,
    pack_pitch), a driver seat mass (+1 DoF: seat). Immutable: the `with_*` methods return
    modified copies."""

    @staticmethod
    def paper_ev(battery: Optional[Tuple[float, float]] = None) -> FullCar:
        """The paper's car (Table 2), battery at (e, f) m from the body CG (e forward, f left)."""
    @staticmethod
    def paper_ev_mounted(battery: Optional[Tuple[float, float]] = None) -> FullCar:
        """The preset `paper-ev-mounted`: the paper's car, its battery a pack on four
        illustrative elastic mounts (10 DoF), the pack's CG at (e, f) m."""
    @staticmethod
    def preset(name: str, battery: Optional[Tuple[float, float]] = None) -> FullCar:
        """An embedded preset by name (`paper-ev`, `paper-ev-mounted`)."""
    @staticmethod
    def from_toml(path: Path) -> FullCar:
        """The `[vehicle]` of a study file, or a vehicle file; errors as the CLI's."""
    @staticmethod
    def from_dict(description: dict) -> FullCar:
        """A vehicle from the keys of a study file's `[vehicle]` table."""
    def to_dict(self) -> dict:
        """Every parameter, by the keys of a vehicle file."""
    def with_battery(self, e_m: float, f_m: float) -> FullCar:
        """The same car with its battery at (e_m, f_m), m."""
    def with_payload(self, name: str, mass_kg: float, x_m: float, y_m: float) -> FullCar:
        """The same car with one more payload point mass at body point (x_m, y_m), m."""
    def without_payloads(self) -> FullCar: ...
    @property
    def payloads(self) -> list[Tuple[str, float, float, float]]:
        """The payloads besides the battery, (name, mass_kg, x_m, y_m)."""
    def with_battery_mounts(
        self,
        mounts: Optional[Sequence[Union[Tuple[str, float, float, float, float], dict]]] = None,
        roll_inertia_kg_m2: Optional[float] = None,
        pitch_inertia_kg_m2: Optional[float] = None,
        length_m: Optional[float] = None,
        width_m: Optional[float] = None,
    ) -> FullCar:
        """The battery as a pack on elastic mounts: mounts (name, x_m, y_m, stiffness_n_per_m,
        damping_n_s_per_m) at pack-frame points; what is left out keeps the car's pack, else
        the illustrative one of `paper-ev-mounted`."""
    def rigid_battery(self) -> FullCar:
        """The stiff-mount limit: the battery rigid at (e, f), the pack's inertias added to the
        body's."""
    @property
    def battery_mounts(self) -> Optional[dict]:
        """The pack and its mounts, or None for a rigid battery."""
    def with_seat(
        self,
        mass_kg: Optional[float] = None,
        stiffness_n_per_m: Optional[float] = None,
        damping_n_s_per_m: Optional[float] = None,
        x_m: Optional[float] = None,
        y_m: Optional[float] = None,
    ) -> FullCar:
        """A driver seat mass on a cushion at body point (x_m, y_m); what is left out keeps the
        car's seat, else the illustrative one (60 kg, 48 000 N/m, 1 200 N·s/m at (0.1, 0.37))."""
    def without_seat(self) -> FullCar: ...
    @property
    def seat(self) -> Optional[dict]: ...
    @property
    def model(self) -> str:
        """`full-car`, `full-car-mounted-battery`, `full-car-seat` or
        `full-car-mounted-battery-seat`."""
    @property
    def battery(self) -> Tuple[float, float]:
        """The battery position (e, f), m."""
    @property
    def battery_mass_kg(self) -> float: ...
    @property
    def wheelbase_m(self) -> float: ...
    @property
    def track_width_m(self) -> float: ...
    @property
    def dofs(self) -> list[str]:
        """The generalized coordinates, in the order of the matrices' rows."""
    @property
    def inputs(self) -> list[str]:
        """The road inputs (FR, FL, RR, RL), the columns of F and of `u`."""
    @property
    def outputs(self) -> list[str]:
        """Every quantity name `outputs=` accepts (docs/quantities.md)."""
    def matrices(self, formulation: Formulation = "consistent") -> Tuple[F64, F64, F64, F64]:
        """(M, C, K, F): n×n, n×n, n×n, n×4 (n = len(dofs)), of M q̈ + C q̇ + K q = F u, SI units."""
    def gravity_load(self, formulation: Formulation = "consistent") -> F64:
        """The gravity load W (n), N and N·m."""
    def static_equilibrium(self, formulation: Formulation = "consistent") -> F64:
        """δ_st = K⁻¹W (n), m and rad."""
    def __eq__(self, other: object) -> bool: ...

class _Model:
    """What QuarterCar, HalfCar and GeneralModel share (docs/models.md)."""

    @property
    def dofs(self) -> list[str]:
        """The generalized coordinates, in the order of the matrices' rows."""
    @property
    def inputs(self) -> list[str]:
        """The road inputs, the columns of F and of `u`."""
    @property
    def outputs(self) -> list[str]:
        """Every quantity name `outputs=` accepts."""
    @property
    def model(self) -> str:
        """`quarter-car`, `half-car` or `general`."""
    def matrices(self) -> Tuple[F64, F64, F64, F64]:
        """(M, C, K, F) of M q̈ + C q̇ + K q = F u + F_c u̇, SI units."""
    def input_damping(self) -> F64:
        """F_c, the tyre damping's force per unit road velocity (zero without tyre damping)."""
    def gravity_load(self) -> F64: ...
    def static_equilibrium(self) -> F64: ...
    def __eq__(self, other: object) -> bool: ...

class QuarterCar(_Model):
    """The 2-DoF quarter car: q = [body, wheel], one road input u. `QuarterCar()` is the preset
    `quarter-car`; keywords override its parameters (`sprung_mass_kg`, `unsprung_mass_kg`,
    `spring_n_per_m`, `damper_n_s_per_m`, `tyre_stiffness_n_per_m`, `tyre_damping_n_s_per_m`)."""

    def __init__(self, **parameters: float) -> None: ...
    @staticmethod
    def from_dict(description: dict) -> QuarterCar: ...
    @staticmethod
    def from_toml(path: Path) -> QuarterCar:
        """A `model = "quarter-car"` file; errors as the CLI's."""
    def to_dict(self) -> dict: ...

class HalfCar(_Model):
    """The 4-DoF half car: q = [heave, pitch, wheel_f, wheel_r], inputs u_f, u_r in one track.
    `HalfCar()` is the preset `half-car`; keywords override its parameters (`body_mass_kg`,
    `pitch_inertia_kg_m2`, `a_m`, `b_m`, per axle [front, rear] `spring_n_per_m`, …,
    `battery_mass_kg`, `battery_e_m`)."""

    def __init__(self, **parameters: Union[float, Sequence[float]]) -> None: ...
    @staticmethod
    def from_dict(description: dict) -> HalfCar: ...
    @staticmethod
    def from_toml(path: Path) -> HalfCar:
        """A `model = "half-car"` file; errors as the CLI's."""
    def to_dict(self) -> dict: ...

class GeneralModel(_Model):
    """A model of named parts: bodies (with payloads), point masses, springs, dampers, wheels,
    outputs (docs/models.md#the-general-model)."""

    @staticmethod
    def from_dict(description: dict) -> GeneralModel: ...
    @staticmethod
    def from_toml(path: Path) -> GeneralModel:
        """A `model = "general"` file; errors as the CLI's."""

Vehicle = Union[FullCar, QuarterCar, HalfCar, GeneralModel]

def read_vehicle(path: Path) -> Vehicle:
    """Any vehicle file: a FullCar (a full-car file, or a study file's [vehicle]), or the
    QuarterCar, HalfCar or GeneralModel its `model` key names; errors as the CLI's."""

class Modes:
    """The modes of a car, sorted by natural frequency."""

    freq_hz: F64
    omega_rad_s: F64
    damped_freq_hz: F64
    damping_ratio: F64
    dominant_dof: list[str]
    dominant_share: F64
    shapes: C128
    """(n_dofs, n_modes): column i is mode i's shape, largest component 1."""
    eigenvalues: C128
    charpoly: F64
    """Monic characteristic polynomial, highest power first (numpy.polyval order)."""
    dofs: list[str]
    def __len__(self) -> int: ...

def modes(car: Vehicle, formulation: Formulation = "consistent") -> Modes:
    """Natural frequencies, damping ratios, dominant DoFs and mode shapes of `car`."""

def frf(
    car: Vehicle,
    freq_hz: ArrayLike,
    outputs: Optional[Sequence[str]] = None,
    formulation: Formulation = "consistent",
) -> C128:
    """Frequency response, complex (len(freq_hz), len(outputs), len(car.inputs)), of `outputs`
    to the road inputs (the full car's FR, FL, RR, RL). Default outputs: the full car's heave_m,
    roll_rad, pitch_rad; the quarter car's body_m, wheel_m; the half car's heave_m, pitch_rad;
    a general model's rigid-body DoFs."""

class Road:
    """A two-track road described by spectra: track PSDs, band and left/right coherence."""

    @staticmethod
    def iso8608(
        road_class: str = "A",
        coherence: Union[str, float, None] = None,
        bound: Literal["mean", "lower", "upper"] = "mean",
        band_cpm: Optional[Tuple[float, float]] = None,
        track_spacing_m: Optional[float] = None,
    ) -> Road:
        """An ISO 8608 class A … H; coherence `isotropic` (default), `independent`,
        `identical` or a constant."""
    @staticmethod
    def power_law(
        gd_n0_m3: float,
        waviness: float = 2.0,
        n0_cpm: float = 0.1,
        coherence: Union[str, float, None] = None,
        band_cpm: Optional[Tuple[float, float]] = None,
        track_spacing_m: Optional[float] = None,
    ) -> Road:
        """Gd(n) = gd_n0_m3·(n/n0_cpm)^−waviness on both tracks."""
    @staticmethod
    def from_dict(description: dict, track_width_m: Optional[float] = None) -> Road:
        """A road from the keys of a study file's `[road]` table."""
    @staticmethod
    def from_profile(
        profile: Profile,
        segment_m: Optional[float] = None,
        overlap: Optional[float] = None,
        band_cpm: Optional[Tuple[float, float]] = None,
        coherence: Union[str, float, None] = None,
        estimator: Optional[str] = None,
    ) -> Road:
        """The road estimated from a profile: the smoothed periodogram (default) or Welch."""
    @property
    def band_cpm(self) -> Tuple[float, float]: ...
    def spatial(self, n_cpm: ArrayLike) -> Tuple[F64, F64, C128]:
        """(G_RR, G_LL, G_LR) at n_cpm, m³."""

class Profile:
    """A two-track road profile: elevations (m) at spacing dx_m."""

    def __init__(self, left_m: ArrayLike, right_m: Optional[ArrayLike], dx_m: float) -> None: ...
    @property
    def left_m(self) -> F64: ...
    @property
    def right_m(self) -> F64: ...
    @property
    def dx_m(self) -> float: ...
    @property
    def start_m(self) -> float: ...
    @property
    def length_m(self) -> float: ...
    @property
    def single_track(self) -> bool: ...
    @property
    def distance_m(self) -> F64: ...
    @property
    def keywords(self) -> list[Tuple[str, str]]: ...
    sha256: Optional[str]
    def __len__(self) -> int: ...

def read_profile(path: Path, channels: Literal["left-right", "right-left"] = "left-right") -> Profile:
    """Reads an ERD or CSV profile; errors name the file and line, as the CLI's."""

class Welch:
    """A Welch estimate of a profile's spatial spectra (one-sided, m³ against cycles/m)."""

    n_cpm: F64
    gll_m3: F64
    grr_m3: F64
    glr_m3: C128
    """G_LR ∝ E[L·R*] (scipy.signal.csd(right, left))."""
    coherence: C128
    msc: F64
    @property
    def dn_cpm(self) -> float: ...
    @property
    def segment_m(self) -> float: ...
    @property
    def segment_samples(self) -> int: ...
    @property
    def step_samples(self) -> int: ...
    @property
    def segments(self) -> int: ...
    @property
    def dof(self) -> float: ...

def welch(
    profile: Profile,
    segment_m: float = 102.4,
    overlap: float = 0.5,
    detrend: Literal["linear", "mean", "none"] = "linear",
) -> Welch:
    """Welch estimate of the spatial auto- and cross-spectra and coherence."""

class IsoFit:
    """An ISO 8608 fit of one track."""

    gd_n0_m3: float
    waviness: float
    r_squared: float
    iso_class: str
    gd_n0_w2_m3: float
    iso_class_w2: str
    points: int

def iso8608_fit(
    welch: Welch, band_cpm: Optional[Tuple[float, float]] = None, bands_per_octave: int = 3
) -> dict[str, IsoFit]:
    """ISO 8608 fits of both tracks: {"left": IsoFit, "right": IsoFit}."""

class Iri:
    """The IRI of a profile (ASTM E1926), m/km."""

    right_m_per_km: float
    left_m_per_km: Optional[float]
    mri_m_per_km: float
    segment_m: float
    start_m: F64
    end_m: F64
    right_segments_m_per_km: F64
    left_segments_m_per_km: Optional[F64]

def iri(profile: Profile, segment_m: float = 100.0) -> Iri:
    """The International Roughness Index of each track, whole and per segment."""

def synthesize(
    road: Road,
    length_m: float,
    dx_m: float,
    seed: int = 0,
    method: Literal["ifft", "sinusoid"] = "ifft",
    exact_coherence: bool = False,
) -> Profile:
    """A seeded two-track profile realising the road's spectra and coherence."""

def response_psd(
    car: Vehicle,
    road: Road,
    speed_mps: float,
    freq_hz: Optional[ArrayLike] = None,
    outputs: Optional[Sequence[str]] = None,
    formulation: Formulation = "consistent",
) -> F64:
    """One-sided response PSDs (len(freq_hz), len(outputs)), unit²/Hz."""

def response_rms(
    car: Vehicle,
    road: Road,
    speeds_mps: ArrayLike,
    freq_hz: Optional[ArrayLike] = None,
    outputs: Optional[Sequence[str]] = None,
    band_hz: Optional[Tuple[float, float]] = None,
    formulation: Formulation = "consistent",
) -> F64:
    """RMS (len(speeds_mps), len(outputs)) about static equilibrium, SI units."""

def simulate(
    car: Vehicle,
    u: ArrayLike,
    dt_s: float,
    outputs: Optional[Sequence[str]] = None,
    formulation: Formulation = "consistent",
) -> F64:
    """Time-domain response (len(u), len(outputs)) to road inputs u (n, 4), m, at t_k = k·dt_s."""

class Study:
    """A study: vehicle, battery cases, speeds, road, grid and vibration indices. Immutable."""

    @staticmethod
    def paper() -> Study:
        """The paper's study (nine cases, 1…46 m/s, ISO 8608 class A, isotropic)."""
    @staticmethod
    def from_toml(path: Path) -> Study:
        """A study file; errors as the CLI's."""
    @staticmethod
    def from_dict(description: dict) -> Study:
        """A study from the keys of a study file."""
    def with_cases(self, cases: Sequence[Union[Tuple[float, float], Tuple[str, float, float]]]) -> Study: ...
    def with_road(self, road: Road) -> Study: ...
    def with_vehicle(self, car: FullCar) -> Study: ...
    def with_speeds(self, speeds_mps: ArrayLike, report_mps: Optional[Sequence[float]] = None) -> Study: ...
    def with_formulation(self, formulation: Formulation) -> Study: ...
    @property
    def name(self) -> str: ...
    @property
    def cases(self) -> list[Tuple[str, float, float]]: ...
    @property
    def speeds_mps(self) -> F64: ...
    @property
    def quantities(self) -> list[str]: ...
    @property
    def formulation(self) -> str: ...
    @property
    def vehicle(self) -> FullCar: ...
    def run(self, psd_speeds: Literal["report", "all"] = "report") -> StudyResult:
        """Runs the study (GIL released, cases in parallel)."""

class StudyResult:
    """The result of Study.run()."""

    rms: F64
    """(cases, speeds, quantities), about static equilibrium, SI units."""
    quantities: list[str]
    units: list[str]
    speeds_mps: F64
    freqs_hz: F64
    static_q: F64
    @property
    def cases(self) -> list[Tuple[str, float, float]]: ...
    @property
    def natural_freq_hz(self) -> F64: ...
    def index(self, set: Optional[str] = None) -> dict: ...
    def to_pandas(self, table: Literal["rms", "index"] = "rms"): ...
