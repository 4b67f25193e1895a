"""The linear single-track (bicycle) model that gives the manoeuvres their lateral acceleration.

.. pydrake_system::

    name: SingleTrack
    input_ports:
    - steer_angle_rad
    - speed_m_per_s
    output_ports:
    - lateral_acceleration_m_per_s2
    - yaw_rate_rad_per_s

Continuous states: lateral velocity v (m/s) and yaw rate r (rad/s) of the whole car (mass m, yaw
inertia I_z, CM a behind the front axle and b ahead of the rear one), linear tyres of cornering
stiffness C_f, C_r per axle, forward speed U an input (so a braking turn stays one model)::

    m (v' + U r) = F_f + F_r,      I_z r' = a F_f - b F_r,
    F_f = C_f (delta - (v + a r) / U),      F_r = -C_r (v - b r) / U,
    a_y = v' + U r = (F_f + F_r) / m   (positive to the left, Drake's +y).

``delta`` is the road-wheel steer angle (the steering wheel's divided by the steering ratio).
Against the thesis's multibody vehicle (AutoSim) this leaves out: tyre saturation and load
sensitivity (lateral forces stay linear up to 10 m/s^2), roll steer and compliance steer, the
lateral load transfer's feedback on the tyres, longitudinal slip, aerodynamics, and the coupling
of the suspension's motion back into the yaw dynamics; its a_y and the manoeuvre's a_x drive the
full car's load-transfer inputs only (:mod:`savgs_drake.systems.full_car_plant`). Double and
AutoDiffXd.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS

from savgs_drake.params import SingleTrackParams, Vehicle


@dc.dataclass(frozen=True)
class SingleTrackModel:
    """The numbers of the model, from ``vehicle_gt.yaml`` and ``single_track.yaml``."""

    mass_kg: float
    yaw_inertia_kg_m2: float
    a_m: float
    b_m: float
    cornering_stiffness_front_N_per_rad: float
    cornering_stiffness_rear_N_per_rad: float
    steering_ratio: float

    @staticmethod
    def of(vehicle: Vehicle, tyres: SingleTrackParams) -> "SingleTrackModel":
        """The GT's whole mass (body and four wheels), yaw inertia and axle positions (CM from the
        front weight fraction), the tyres of ``tyres``."""
        mass = vehicle.sprung_mass_kg + 2 * (vehicle.unsprung_mass_front_kg
                                             + vehicle.unsprung_mass_rear_kg)
        a = vehicle.wheelbase_m * (1.0 - vehicle.front_weight_fraction)
        return SingleTrackModel(mass, vehicle.Izz_kg_m2, a, vehicle.wheelbase_m - a,
                                tyres.cornering_stiffness_front_N_per_rad,
                                tyres.cornering_stiffness_rear_N_per_rad, tyres.steering_ratio)

    def understeer_gradient_rad_per_m_per_s2(self) -> float:
        """K in delta = L / R + K a_y (positive: understeer)."""
        L = self.a_m + self.b_m
        return self.mass_kg / L * (self.b_m / self.cornering_stiffness_front_N_per_rad
                                   - self.a_m / self.cornering_stiffness_rear_N_per_rad)

    def steady_steer_rad(self, lateral_acceleration_m_per_s2: float, speed_m_per_s: float) -> float:
        """The road-wheel angle that holds ``lateral_acceleration_m_per_s2`` at the speed (the
        model's steady state: delta = (L / U^2 + K) a_y)."""
        L = self.a_m + self.b_m
        return (L / speed_m_per_s**2 + self.understeer_gradient_rad_per_m_per_s2()) \
            * lateral_acceleration_m_per_s2

    def derivatives(self, v, r, delta, U):
        """(v', r', a_y) for float or AutoDiffXd values."""
        Cf, Cr, a, b = (self.cornering_stiffness_front_N_per_rad,
                        self.cornering_stiffness_rear_N_per_rad, self.a_m, self.b_m)
        Ff = Cf * (delta - (v + a * r) / U)
        Fr = -Cr * (v - b * r) / U
        ay = (Ff + Fr) / self.mass_kg
        return ay - U * r, (a * Ff - b * Fr) / self.yaw_inertia_kg_m2, ay


@TemplateSystem.define("SingleTrack_", T_list=SCALARS)
def SingleTrack_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, model: SingleTrackModel, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.model = model
            self.DeclareVectorInputPort("steer_angle_rad", 1)
            self.DeclareVectorInputPort("speed_m_per_s", 1)
            self.DeclareContinuousState(BasicVector_[T](np.zeros(2)))
            self.DeclareVectorOutputPort("lateral_acceleration_m_per_s2", 1, self._calc_ay)
            self.DeclareVectorOutputPort("yaw_rate_rad_per_s", 1, self._calc_r)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.model, converter=converter)

        def _eval(self, context):
            v, r = context.get_continuous_state_vector().CopyToVector()
            delta = self.get_input_port(0).Eval(context)[0]
            U = self.get_input_port(1).Eval(context)[0]
            return r, self.model.derivatives(v, r, delta, U)

        def DoCalcTimeDerivatives(self, context, derivatives):
            _, (vd, rd, _) = self._eval(context)
            derivatives.get_mutable_vector().SetFromVector(np.array([vd, rd]))

        def _calc_ay(self, context, output):
            output.SetFromVector(np.array([self._eval(context)[1][2]]))

        def _calc_r(self, context, output):
            output.SetFromVector(np.array([self._eval(context)[0]]))

    return Impl


SingleTrack = SingleTrack_[None]
