"""A hand-built GMR for system tests: a straight reach along x₁ at 0.02 m/s over 10 s whose
tangential and normal spread change slowly, with the path at rest after t = 10 s."""

import numpy as np

from lfd_drake.learning import Gmr

SPEED = 0.02
START = np.array([-0.1, 0.0])


def straight_reach_gmr(sigma_t=(0.004, 0.008, 0.003, 0.006), sigma_n=(0.003, 0.006, 0.002, 0.005)):
    centres = np.array([1.0, 4.0, 7.0, 10.0])
    time_variance = 1.5**2
    means, covariances = [], []
    for t, st, sn in zip(centres, sigma_t, sigma_n, strict=True):
        means.append([*(START + [SPEED * t, 0.0]), t])
        gain = np.array([SPEED, 0.0])
        covariance = np.zeros((3, 3))
        covariance[:2, :2] = np.diag([st**2, sn**2]) + np.outer(gain, gain) * time_variance
        covariance[:2, 2] = covariance[2, :2] = gain * time_variance
        covariance[2, 2] = time_variance
        means[-1] = means[-1]
        covariances.append(covariance)
    return Gmr(np.full(4, 0.25), np.array(means), np.array(covariances))
