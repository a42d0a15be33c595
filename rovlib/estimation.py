"""Speed estimated from sampled depth: the steady-state Kalman filter of the heave model linearized at rest.

`speed_filter` designs it with `control.dlqe`; a `rovlib.KalmanSpeed` sensor runs it in `rovlib.simulate`, and
`rovlib.digital.speed_sensor` picks it by name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from ._validate import finite_array, positive, sample_time_in_range
from .vehicles import Vehicle, get_vehicle

__all__ = ["SpeedFilter", "speed_filter", "TRACKING_INDEX_RANGE"]

TRACKING_INDEX_RANGE = (1e-8, 1e6)
"""Allowed tracking index ``acceleration_std T**2 / noise_std`` of `speed_filter`, where `control.dlqe` gives the
steady-state gain to better than 1e-8 (checked against the closed form of the alpha-beta filter)."""


@dataclass(frozen=True)
class SpeedFilter:
    """A steady-state Kalman filter for depth and speed from sampled depth.

    Attributes
    ----------
    A, B, C : ndarray
        The heave model linearized at rest, sampled with a zero-order hold: state ``[z, z']``, input thrust [N].
    gain : ndarray, shape (2,)
        Kalman gain L of the update ``x = x_pred + L (z_measured - z_pred)``.
    sample_time : float
        [s].
    noise_std, acceleration_std : float
        Depth noise [m] and process noise on the acceleration [m/s^2] the filter is tuned for.

    Raises
    ------
    ValueError
        If a matrix has the wrong shape or a non-finite entry, or a time or a noise level is not > 0.
    TypeError
        If a field is not numeric.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    gain: np.ndarray
    sample_time: float
    noise_std: float
    acceleration_std: float

    def __post_init__(self) -> None:
        for name, shape in (("A", (2, 2)), ("B", (2,)), ("C", (2,)), ("gain", (2,))):
            object.__setattr__(self, name, finite_array(name, getattr(self, name), shape))
        object.__setattr__(self, "sample_time", sample_time_in_range("sample_time", self.sample_time))
        object.__setattr__(self, "noise_std", positive("noise_std", self.noise_std, "m"))
        object.__setattr__(self, "acceleration_std", positive("acceleration_std", self.acceleration_std, "m/s^2"))

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues of the estimation error ``(I - L C) A``."""
        return np.linalg.eigvals((np.eye(2) - np.outer(self.gain, self.C)) @ self.A)

    def check_sample_time(self, sample_time: float) -> float:
        """Return `sample_time` if the filter was designed for it, or raise: its matrices and gain hold only there.

        Parameters
        ----------
        sample_time : float
            The sample time of the loop the filter is to run in [s].

        Returns
        -------
        float

        Raises
        ------
        ValueError
            If `sample_time` differs from the filter's `sample_time` (relative tolerance 1e-9).
        TypeError
            If `sample_time` is not a real number.
        """
        T = positive("sample_time", sample_time, "s")
        if not math.isclose(T, self.sample_time, rel_tol=1e-9):
            raise ValueError(f"sample_time: the speed filter was designed for a sample time of {self.sample_time:g} "
                             f"s; got {T:g} s. Design one for this loop: speed_filter(model, {T:g}, noise_std)")
        return T


def speed_filter(model: Vehicle | str, sample_time: float, noise_std: float,
                 acceleration_std: float = 0.01) -> SpeedFilter:
    """Steady-state Kalman filter for depth and speed on the double integrator ``m z'' = u``.

    Parameters
    ----------
    model : Vehicle or str
        The model (its mass).
    sample_time : float
        Sample time T in `SAMPLE_TIME_RANGE` ([1e-6, 1e4] s).
    noise_std : float
        Standard deviation of the depth measurement, > 0 [m].
    acceleration_std : float, optional
        Standard deviation of the unmodelled acceleration (drag, disturbances), > 0 [m/s^2]; default 0.01.

    Returns
    -------
    SpeedFilter

    Raises
    ------
    ValueError
        If an argument is out of range, or the tracking index ``acceleration_std T**2 / noise_std`` is outside
        `TRACKING_INDEX_RANGE`.

    Notes
    -----
    The gain comes from `control.dlqe` with the process noise entering as an acceleration held over the sample,
    ``G = [T^2/2, T]``, and the measurement covariance ``noise_std**2``. `control.dlqe` returns the predictor gain
    ``A M``; the filter here updates the prediction with the innovation gain ``M``.
    """
    model = get_vehicle(model, "model")
    T = sample_time_in_range("sample_time", sample_time)
    noise_std = positive("noise_std", noise_std, "m")
    acceleration_std = positive("acceleration_std", acceleration_std, "m/s^2")
    index = acceleration_std * T**2 / noise_std
    low, high = TRACKING_INDEX_RANGE
    if not low <= index <= high:
        raise ValueError(f"sample_time, noise_std, acceleration_std: the tracking index acceleration_std T**2 / "
                         f"noise_std = {index:.3g} is outside [{low:g}, {high:g}], where the steady-state Kalman "
                         f"gain cannot be computed accurately")
    A = np.array([[1.0, T], [0.0, 1.0]])
    B = np.array([T**2 / (2 * model.mass), T / model.mass])
    C = np.array([1.0, 0.0])
    G = np.array([[T**2 / 2], [T]])
    predictor, _, _ = control.dlqe(A, G, C.reshape(1, 2), [[acceleration_std**2]], [[noise_std**2]])
    gain = np.linalg.solve(A, np.ravel(predictor))  # dlqe's gain acts on the next prediction: L = A M
    return SpeedFilter(A=A, B=B, C=C, gain=gain, sample_time=T, noise_std=noise_std,
                       acceleration_std=acceleration_std)
