"""Models: where chains come from, as `Chain` objects.

Owns loading (`load_model`: builtin xacro models, URDF and xacro files, URDF strings), the
builtin model files (`files`: render, check), the URDF extension elements (`extensions`),
third-party limbs (`limbs`: mount, reduce), anthropometric presets (`anthropometry`, `people`)
and the private xacro and resource helpers. Imports the chain, coordinates and elements only;
everything else imports it.
"""

from exochain.models._resources import BUILTIN_MODELS, example_robot_data_robots
from exochain.models.loading import load_model

__all__ = ["BUILTIN_MODELS", "example_robot_data_robots", "load_model"]
