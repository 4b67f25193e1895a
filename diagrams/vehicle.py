"""The vehicle's builder: the full car's (:mod:`savgs_drake.diagrams.full_car`) with the vehicle
plant and its virtual driver.

.. pydrake_system::

    name: Vehicle
    input_ports: (as the full car's)
    output_ports: (logged) the full car's, and the vehicle's motion (``vehicle_motion``), each
                  tyre's longitudinal and lateral force, the front steer angles, the wheels'
                  spin speeds and the driver's
                  steering-wheel angle, drive and brake torques

Every full-car scheme runs on it unchanged: the vehicle plant
(:func:`savgs_drake.systems.vehicle_plant.make_vehicle_plant`) exports the full car's ports, so
the controllers read the vehicle's own heave, pitch, roll, accelerations and deflections; the
designs stay the FCL's. What replaces the full car's D'Alembert loads is the
:class:`VirtualDriver` of the config's manoeuvre (:mod:`savgs_drake.systems.vehicle_manoeuvres`),
or on an ISO road a driver holding the road's speed, straight. The road's profile is in time at
that speed, as the full car's.
"""

from __future__ import annotations

import dataclasses as dc

from savgs_drake.diagrams.full_car import (
    CarBuild,
    FullCarConfig,
    FullCarDiagramHandles,
    FullCarParams,
    make_full_car_diagram,
)
from savgs_drake.diagrams.rig import Prepared
from savgs_drake.systems.full_car_plant import CORNERS
from savgs_drake.systems.magic_formula_tyres import SIGNALS as TYRE_SIGNALS
from savgs_drake.systems.manoeuvre_sources import BRAKE_IN_TURN_LATERAL_M_PER_S2
from savgs_drake.systems.vehicle_manoeuvres import (
    LANE_CHANGE_SPEED_KMH,
    VEHICLE_MANOEUVRES,
    vehicle_manoeuvre,
)
from savgs_drake.systems.vehicle_motion import SIGNALS as MOTION_SIGNALS
from savgs_drake.systems.vehicle_plant import make_vehicle_plant
from savgs_drake.systems.virtual_driver import VirtualDriver

from savgs_drake import validate as check
from savgs_drake.params import VehicleDynamics, load_vehicle, load_vehicle_dynamics

DRIVER_SIGNALS = ("steering_wheel_angle_rad", "drive_torque_Nm", "brake_torque_Nm")


@dc.dataclass
class VehicleConfig(FullCarConfig):
    """A full-car config for the vehicle: the same schemes, roads and variations; its manoeuvres
    add the lane change."""

    MANOEUVRES = VEHICLE_MANOEUVRES
    lane_change_speed_kmh: float = LANE_CHANGE_SPEED_KMH
    """The lane change's entry speed (ISO 3888-2's result is the highest one passed)."""
    brake_in_turn_lateral_m_per_s2: float = BRAKE_IN_TURN_LATERAL_M_PER_S2
    """The lateral acceleration the brake in a turn brakes from (the thesis's 7 m/s^2)."""
    step_steer_road_wheel_rad: float | None = None
    """The step steer's road-wheel angle (None: sized on the linear model for the target a_y;
    :func:`savgs_drake.studies.vehicle.size_step_steer` finds the vehicle's own)."""

    def _check_fields(self):
        super()._check_fields()
        check.number("lane_change_speed_kmh", self.lane_change_speed_kmh, 1.0, 300.0)
        check.number("brake_in_turn_lateral_m_per_s2", self.brake_in_turn_lateral_m_per_s2)
        check.optional_number("step_steer_road_wheel_rad", self.step_steer_road_wheel_rad)

    def manoeuvre_profile(self):
        """The :class:`VehicleManoeuvre` of ``manoeuvre``, or on a road the straight run at the
        road's speed."""
        dynamics = load_vehicle_dynamics()
        if not self.manoeuvre:
            return vehicle_manoeuvre("straight", load_vehicle(), dynamics,
                                     speed_kmh=self.road.forward_speed_kmh,
                                     duration_s=self.road.duration_s)
        return vehicle_manoeuvre(self.manoeuvre, load_vehicle(), dynamics,
                                 lateral_acceleration_m_per_s2=self.lateral_acceleration_m_per_s2,
                                 brake_in_turn_lateral_m_per_s2=self.brake_in_turn_lateral_m_per_s2,
                                 step_steer_road_wheel_rad=self.step_steer_road_wheel_rad,
                                 speed_kmh=self.lane_change_speed_kmh)


@dc.dataclass
class VehicleParams(FullCarParams):
    """:class:`FullCarParams` and the vehicle's own (``vehicle_dynamics.yaml``)."""

    dynamics: VehicleDynamics = None

    @classmethod
    def load(cls, config: VehicleConfig, **kwargs) -> VehicleParams:
        if not isinstance(config, VehicleConfig):
            raise TypeError(f"config = {type(config).__name__}: a VehicleConfig is needed")
        base = FullCarParams.load(config, **kwargs)
        return cls(**{f.name: getattr(base, f.name) for f in dc.fields(FullCarParams)},
                   dynamics=load_vehicle_dynamics())

    def plant_kwargs(self) -> dict:
        return {**super().plant_kwargs(), "dynamics": self.dynamics}


@dc.dataclass
class VehicleDiagramHandles(FullCarDiagramHandles):
    driver: object = None

    def start(self, context):
        """The trim (at rest), then moving: the body at the manoeuvre's start, at its initial
        speed along +x, every wheel rolling at it (its static rolling radius)."""
        tr = super().start(context)
        ch, m = self.car_handles, self.manoeuvre
        plant = ch.plant
        pc = plant.GetMyMutableContextFromRoot(context)
        q, v = plant.GetPositions(pc).copy(), plant.GetVelocities(pc).copy()
        q[ch.q_index["x"]] = m.start_x_m
        v[ch.v_index["x"]] = m.initial_speed_m_per_s
        loss = ch.dynamics.wheel.rolling_radius_loss
        for c in CORNERS:
            p = ch.corner_params[c.split("_")[0]]
            deflection = tr.outputs[f"{c}_tyre_deflection_m"]
            v[ch.v_index[f"{c}/wheel_spin"]] = m.initial_speed_m_per_s / (
                p.tyre.radius_m - loss * deflection)
        plant.SetPositions(pc, q)
        plant.SetVelocities(pc, v)
        return tr


def _add_driver(builder, car, handles, params, book):
    """The virtual driver of the config's manoeuvre into the vehicle's driver inputs; the
    vehicle's signals logged."""
    handles.manoeuvre = params.manoeuvre
    driver = builder.AddNamedSystem("driver", VirtualDriver(params.manoeuvre.plan,
                                                            handles.car_handles.time_step_s))
    builder.Connect(car.GetOutputPort("vehicle_kinematics"), driver.GetInputPort("vehicle_kinematics"))
    for name in DRIVER_SIGNALS:
        builder.Connect(driver.GetOutputPort(name), car.GetInputPort(name))
        book.add(name, driver.GetOutputPort(name), [name])
    handles.driver = driver
    book.add("vehicle_motion", car.GetOutputPort("vehicle_motion"), list(MOTION_SIGNALS))
    for s in TYRE_SIGNALS[:2]:
        book.add(s, car.GetOutputPort(s), [f"{c}_{s}" for c in CORNERS])
    book.add("steer_angle_rad", car.GetOutputPort("steer_angle_rad"),
             [f"{c}_steer_angle_rad" for c in CORNERS[:2]])
    book.add("wheel_speed_rad_per_s", car.GetOutputPort("wheel_speed_rad_per_s"),
             [f"{c}_wheel_speed_rad_per_s" for c in CORNERS])


VEHICLE = CarBuild("vehicle", make_vehicle_plant, VehicleDiagramHandles, _add_driver)


def make_vehicle_diagram(config: VehicleConfig, prepared, *, road=None, meshcat=None,
                         open_loop: bool = False):
    """:func:`make_full_car_diagram` on the vehicle (``prepared``:
    :func:`savgs_drake.studies.designs.prepare_vehicle`)."""
    check.instance("config", config, VehicleConfig)
    check.instance("prepared", prepared, Prepared, "a Prepared (prepare_vehicle(config) makes one)")
    if not isinstance(prepared.params, VehicleParams):
        raise TypeError(f"prepared.params = {type(prepared.params).__name__}: a VehicleParams "
                        "(prepare_vehicle(config)) is needed")
    return make_full_car_diagram(config, prepared, road=road, meshcat=meshcat,
                                 open_loop=open_loop, build=VEHICLE)
