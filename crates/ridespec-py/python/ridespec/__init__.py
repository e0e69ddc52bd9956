"""ridespec: random-vibration analysis of road vehicles, with NumPy arrays in and out.

The same compiled engine as the ``ridespec`` command line and Rust library: a 7-DoF full car
with a battery at (e, f), ISO 8608 roads, frequency responses, response PSDs and RMS over a speed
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
    Iri,
    IsoFit,
    Modes,
    Profile,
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
    response_psd,
    response_rms,
    simulate,
    synthesize,
    welch,
)

__all__ = [
    "Error",
    "FullCar",
    "Iri",
    "IsoFit",
    "Modes",
    "Profile",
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
    "response_psd",
    "response_rms",
    "simulate",
    "synthesize",
    "welch",
]
