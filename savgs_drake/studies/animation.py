"""``savgs-drake animate``: a case replayed in Meshcat and saved as one HTML file that plays offline.

The scheme's diagram is built with a ``MeshcatVisualizer`` on the car's ``geometry_query`` port
(the bodies' visual geometry from the SDF: body, wishbones, upright, tyre, link, strut), the run
is recorded at ``FPS`` frames per second, and the road is drawn as the profile under the left and
right wheels, moved backwards in the recording at the car's speed (the quarter car: a road
patch under its tyre, moved up and down). The vehicle drives over the ground for real: its path
(and the lane change's cones, or the ISO road's profile) is drawn on the ground, and the whole
scene is moved so that the car stays in the camera's view as it drives, steers and turns.
``Meshcat.StaticHtml`` then gives a page with meshcat's script inline. Nothing here runs unless
asked: a normal ``simulate`` has no visualizer (the geometry is registered but never evaluated).
"""

import contextlib
import logging

import numpy as np
from pydrake.geometry import Box, Cylinder, Meshcat, Rgba
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator

from savgs_drake.analysis.monitor import operating_points
from savgs_drake.atomic import atomic_write_text
from savgs_drake.progress import simulation_progress

FPS = 30.0
CAMERA_FULL = ([-3.0, -3.6, 1.6], [0.2, 0.0, 0.35])
"""Camera and target (m, world): a three-quarter view of the car from behind on its right."""
CAMERA_QUARTER = ([-2.2, 0.5, 0.6], [0.0, 0.35, 0.35])
"""Looking forward along the corner's x: its mechanism moves in the y-z plane."""
ROAD_RGBA = Rgba(0.25, 0.25, 0.25, 1.0)
ROAD_POINT_SPACING_M = 0.05


def _road_lines(meshcat, handles):
    """The full car's road: the profile under the left and right front wheels as two lines in
    ``/road``, laid out along x from the front axle; returns the distance driven at time t."""
    from savgs_drake.diagrams.full_car import road_profiles
    from savgs_drake.systems.full_car_plant import CORNERS, corner_layout

    config, vehicle = handles.config, handles.car_handles.vehicle
    layout = corner_layout(vehicle)
    if handles.manoeuvre is not None:
        t = np.asarray(handles.manoeuvre.time_s)
        v = np.asarray(handles.manoeuvre.speed_m_per_s)
        z = np.zeros((len(CORNERS), len(t)))
    else:
        t, z, _ = road_profiles(config.road, vehicle.wheelbase_m)
        speed = config.road.bump_speed_kmh if config.road.kind == "bump-left" else config.road.speed_kmh
        v = np.full(len(t), speed / 3.6)
    # Distance driven: the trapezoid integral of the speed.
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    _front_tracks(meshcat, "/road", s, z, layout)
    return lambda time: float(np.interp(time, t, s))


def _front_tracks(meshcat, root, s, z, layout, x0=0.0):
    """The road under the front wheels as the lines ``root/left_track`` and ``root/right_track``:
    heights ``z`` (corner order) at distances ``s`` ahead of the front axle, the axle at ``x0``
    (plus its place in ``layout``), one point every ``ROAD_POINT_SPACING_M``."""
    from savgs_drake.systems.full_car_plant import CORNERS

    keep = np.unique(np.searchsorted(s, np.arange(0.0, s[-1] + 1e-9, ROAD_POINT_SPACING_M)))
    keep = keep[keep < len(s)]
    for k, c in enumerate(CORNERS[:2]):
        x, y = layout[c]
        pts = np.vstack([x0 + x + s[keep], np.full(len(keep), y), z[k, keep]])
        meshcat.SetLine(f"{root}/{c.split('_')[1]}_track", pts, 3.0, ROAD_RGBA)


def _record_path(meshcat, path, position, duration_s):
    """Move ``path`` to ``position(t)`` (world xyz, m) in every frame of the recording."""
    anim = meshcat.get_mutable_recording()
    for k in range(int(duration_s * FPS) + 1):
        anim.SetTransform(k, path, RigidTransform(position(k / FPS)))


CONE_RGBA = Rgba(0.95, 0.45, 0.05, 1.0)
PATH_RGBA = Rgba(0.2, 0.5, 0.9, 1.0)
SCENE = "/drake"
"""Meshcat's root of the recorded scene: the visualizer's bodies and the vehicle's ground."""


def _vehicle_ground(meshcat, handles):
    """The vehicle's ground under ``SCENE``: the path its driver follows, the lane change's cones
    at each lane's ends, or (an ISO road, straight) the profile under the front wheels."""
    from savgs_drake.diagrams.full_car import road_profiles
    from savgs_drake.systems.full_car_plant import corner_layout

    m, config, vehicle = handles.manoeuvre, handles.config, handles.car_handles.vehicle
    if m.plan.path_xy is not None:
        path = m.plan.path_xy
        meshcat.SetLine(f"{SCENE}/ground/path", np.vstack([path.T, np.full(len(path), 0.005)]),
                        2.0, PATH_RGBA)
    for i, (x0, x1, centre, width) in enumerate(m.lanes):
        for j, (x, side) in enumerate((x, side) for x in (x0, x1) for side in (-1, 1)):
            name = f"{SCENE}/ground/cone_{i}_{j}"
            meshcat.SetObject(name, Cylinder(0.12, 0.5), CONE_RGBA)
            meshcat.SetTransform(name, RigidTransform(
                RotationMatrix.MakeXRotation(np.pi / 2), [x, centre + side * (width / 2 + 0.12), 0.25]))
    if not config.manoeuvre:
        t, z, _ = road_profiles(config.road, vehicle.wheelbase_m)
        _front_tracks(meshcat, f"{SCENE}/ground", m.initial_speed_m_per_s * t, z,
                      corner_layout(vehicle), x0=m.start_x_m)


@contextlib.contextmanager
def _drake_log_quiet():
    """Drake's logger (spdlog, forwarded to Python's ``logging`` as ``drake``) at WARNING while the
    block runs: Meshcat's "listening for connections at http://localhost:7000" is an INFO line."""
    logger = logging.getLogger("drake")
    level = logger.level
    logger.setLevel(max(logging.WARNING, level))
    try:
        yield
    finally:
        logger.setLevel(level)


def animate(config, out_html, prepared, *, duration_s=None, live=False, meshcat=None):
    """Run ``config`` (a ``FullCarConfig`` or ``QuarterCarConfig``, with its ``prepared``
    parameters, trim and design) for its case's duration (or
    ``duration_s``, if shorter) with the visualizer recording, and write ``out_html``. ``live``:
    also show it while it runs, at real time, on ``meshcat``'s port. Returns what was written."""
    from savgs_drake.diagrams.full_car import FullCarConfig, make_full_car_diagram
    from savgs_drake.diagrams.quarter_car import make_quarter_car_diagram
    from savgs_drake.diagrams.vehicle import VehicleConfig, make_vehicle_diagram

    if meshcat is None:
        with contextlib.nullcontext() if live else _drake_log_quiet():
            meshcat = Meshcat()  # announces its port on drake's logger: said only when live
    full = isinstance(config, FullCarConfig)
    vehicle = isinstance(config, VehicleConfig)
    make = make_vehicle_diagram if vehicle else make_full_car_diagram if full else \
        make_quarter_car_diagram
    diagram, handles = make(config, prepared, meshcat=meshcat)
    end = handles.duration_s if full else config.road.duration_s
    if duration_s is not None:
        end = min(end, duration_s)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    if live:
        sim.set_target_realtime_rate(1.0)
    meshcat.SetCameraPose(*(CAMERA_FULL if full else CAMERA_QUARTER))
    meshcat.StartRecording(FPS, set_visualizations_while_recording=live)
    with simulation_progress(sim, end, f"{config.scheme} (recording)"):
        if vehicle:
            _vehicle_ground(meshcat, handles)
            handles.advance(sim, end)
        elif full:
            distance = _road_lines(meshcat, handles)
            handles.advance(sim, end)
        else:
            meshcat.SetObject("/road/patch", Box(0.5, 0.4, 0.02), ROAD_RGBA)
            sim.AdvanceTo(end)
    meshcat.StopRecording()
    if vehicle:
        # The camera stays; the scene moves so that the centre of mass stays under it.
        points = operating_points(handles.loggers, context)
        t_log, x, y = points.time_s, points["x_m"], points["y_m"]
        _record_path(meshcat, SCENE, lambda t: [-float(np.interp(t, t_log, x)),
                                                -float(np.interp(t, t_log, y)), 0.0], end)
    elif full:
        _record_path(meshcat, "/road", lambda t: [-distance(t), 0.0, 0.0], end)
    else:
        points = operating_points(handles.loggers, context)
        t_log, z = points.time_s, points["road_height_m"]
        # The patch is 2 cm thick: its top at the road height.
        _record_path(meshcat, "/road/patch",
                     lambda t: [0.0, 0.0, float(np.interp(t, t_log, z)) - 0.01], end)
    meshcat.PublishRecording()
    html = meshcat.StaticHtml()
    atomic_write_text(out_html, html)
    return {"out": str(out_html), "frames": int(end * FPS) + 1, "duration_s": end,
            "bytes": len(html.encode()), "live_url": meshcat.web_url() if live else None}
