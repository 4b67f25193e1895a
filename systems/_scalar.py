"""Helpers shared by the scalar-convertible Python systems of this package."""

from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_param import List
from pydrake.common.value import Value
from pydrake.math import RigidTransform_
from pydrake.multibody.math import SpatialForce_, SpatialVelocity_
from pydrake.multibody.plant import ExternallyAppliedSpatialForce_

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


def point_force(T, body_index, p_BoBq_B, f_W):
    """An ExternallyAppliedSpatialForce: a pure force ``f_W`` (world frame) at point Bq of body B."""
    force = ExternallyAppliedSpatialForce_[T]()
    force.body_index = body_index
    force.p_BoBq_B = p_BoBq_B
    force.F_Bq_W = SpatialForce_[T](tau=[T(0.0), T(0.0), T(0.0)], f=f_W)
    return force


def point_velocity(X_WB, V_WB, p_BoQ_B):
    """World position and velocity of a point Q fixed to body B."""
    p_WQ = X_WB.multiply(p_BoQ_B)
    v_WQ = V_WB.Shift(X_WB.rotation().multiply(p_BoQ_B)).translational()
    return p_WQ, v_WQ
