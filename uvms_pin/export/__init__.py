"""Export a model to the simulators people run: UUV Simulator URDF, MuJoCo MJCF (docs/export.md)."""
