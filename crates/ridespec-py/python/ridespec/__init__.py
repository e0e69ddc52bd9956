"""ridespec: random-vibration analysis of road vehicles, with NumPy arrays in and out.

The same compiled engine as the ``ridespec`` command line and Rust library: a 7-DoF full car
with a battery at (e, f) and its family (payloads, the battery on elastic mounts, a driver seat:
``FullCar.paper_ev_mounted()``, ``car.with_payload(...)``, ``car.with_seat()``), the quarter car,
the half car and general models of named parts (``QuarterCar()``, ``HalfCar()``,
``read_vehicle(path)``), ISO 8608 roads, frequency responses, response PSDs and RMS over a speed
sweep, the paper's battery-position study, road profiles (ERD/CSV, Welch, ISO 8608 fit, IRI,
synthesis) and a time-domain simulator. Conventions: docs/conventions.md of the repository
(ISO 8855 axes, corners FR, FL, RR, RL, one-sided PSDs in Hz, SI units in every name).

    >>> import numpy as np, ridespec
    >>> car = ridespec.FullCar.paper_ev(battery=(0.3, -0.2))
    >>> f = np.geomspace(0.01, 200, 2048)
    >>> H = ridespec.frf(car, f, outputs=["heave_m", "roll_rad", "pitch_rad"])
    >>> H.shape
    (2048, 3, 4)

Errors raise ``ridespec.Error``, a ``ValueError`` whose message names the argument, or the
file, line, column and key.
"""

from ._ridespec import (
    Error,
    FullCar,
    GeneralModel,
    HalfCar,
    Iri,
    IsoFit,
    Modes,
    Profile,
    QuarterCar,
    Road,
    Study,
    StudyResult,
    Welch,
    __version__,
    frf,
    iri,
    iso8608_fit,
    modes,
    read_profile,
    read_vehicle,
    response_psd,
    response_rms,
    simulate,
    synthesize,
    welch,
)

__all__ = [
    "Error",
    "FullCar",
    "GeneralModel",
    "HalfCar",
    "Iri",
    "IsoFit",
    "Modes",
    "Profile",
    "QuarterCar",
    "Road",
    "Study",
    "StudyResult",
    "Welch",
    "__version__",
    "frf",
    "iri",
    "iso8608_fit",
    "modes",
    "read_profile",
    "read_vehicle",
    "response_psd",
    "response_rms",
    "simulate",
    "synthesize",
    "welch",
]
