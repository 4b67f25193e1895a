"""Helpers shared by the scalar-convertible Python systems of this package."""

import functools

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_param import List
from pydrake.common.value import AbstractValue, Value
from pydrake.math import RigidTransform_
from pydrake.multibody.math import SpatialForce_, SpatialVelocity_
from pydrake.multibody.plant import ExternallyAppliedSpatialForce_
from pydrake.systems.framework import ValueProducer

SCALARS = [float, AutoDiffXd]
"""Scalar types every system here supports: double for simulation, AutoDiffXd for Linearize."""


def poses_value(T):
    """An empty abstract value of MultibodyPlant's ``body_poses`` output type."""
    return Value[List[RigidTransform_[T]]]()


def velocities_value(T):
    """An empty abstract value of MultibodyPlant's ``body_spatial_velocities`` output type."""
    return Value[List[SpatialVelocity_[T]]]()


def spatial_forces_value(T):
    """An empty abstract value of the plant's ``applied_spatial_force`` input type."""
    return Value[List[ExternallyAppliedSpatialForce_[T]]]()


@functools.cache
def _force_classes(T):
    return ExternallyAppliedSpatialForce_[T], SpatialForce_[T]


def point_force(T, body_index, p_BoBq_B, f_W):
    """An ExternallyAppliedSpatialForce: a pure force ``f_W`` (world frame) at point Bq of body B."""
    force_cls, spatial_cls = _force_classes(T)
    force = force_cls()
    force.body_index = body_index
    force.p_BoBq_B = p_BoBq_B
    force.F_Bq_W = spatial_cls(tau=[T(0.0), T(0.0), T(0.0)], f=f_W)
    return force


def point_velocity(X_WB, V_WB, p_BoQ_B):
    """World position and velocity of a point Q fixed to body B (plain numpy: this runs for every
    force element at every step)."""
    R = X_WB.rotation().matrix()
    r = R @ p_BoQ_B
    p_WQ = X_WB.translation() + r
    w = V_WB.rotational()
    v_WQ = V_WB.translational() + np.array([w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                                            w[0] * r[1] - w[1] * r[0]])
    return p_WQ, v_WQ


def to_body(X_WB, p_WQ):
    """Position of a world point Q in the frame of body B."""
    return X_WB.rotation().matrix().T @ (p_WQ - X_WB.translation())


# Branching helpers that work for float and AutoDiffXd alike (AutoDiffXd compares by value).
def smin(a, b):
    return a if a <= b else b


def smax(a, b):
    return a if a >= b else b


def sabs(x):
    return x if x >= 0 else -x


def sclip(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


def value_of(x):
    """The double value of a float or AutoDiffXd."""
    return float(x.value()) if hasattr(x, "value") else float(x)


def declare_cached(system, description, fn):
    """A cache entry holding ``fn(context)`` (any Python object), recomputed only when an input or
    the state changes: several output ports and events can share one computation."""

    def calc(context, abstract_value):
        abstract_value.set_value(fn(context))

    return system.DeclareCacheEntry(
        description, ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=calc),
        {system.all_input_ports_ticket(), system.all_state_ticket()})
