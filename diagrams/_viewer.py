"""The viewer both cars' builders add when asked for one (``meshcat=``): nothing else."""


def add_visualizer(builder, geometry_query, meshcat, publish_period_s: float = 1.0 / 30.0):
    """A ``MeshcatVisualizer`` of the illustration geometry on ``geometry_query`` (the car's
    SceneGraph ``QueryObject`` port), publishing every ``publish_period_s``."""
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role

    params = MeshcatVisualizerParams(publish_period=publish_period_s, role=Role.kIllustration)
    return MeshcatVisualizer.AddToBuilder(builder, geometry_query, meshcat, params)
